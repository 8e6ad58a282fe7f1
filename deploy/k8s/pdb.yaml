# A drain or an upgrade of nodes leaves at least two servers up.
apiVersion: policy/v1
kind: PodDisruptionBudget
metadata:
  name: icedem
  labels:
    app.kubernetes.io/name: icedem
spec:
  minAvailable: 2
  selector:
    matchLabels:
      app.kubernetes.io/name: icedem
