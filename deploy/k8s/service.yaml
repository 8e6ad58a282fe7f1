apiVersion: v1
kind: Service
metadata:
  name: icedem
  labels:
    app.kubernetes.io/name: icedem
spec:
  type: ClusterIP
  selector:
    app.kubernetes.io/name: icedem
  ports:
    - name: http
      port: 80
      targetPort: http
