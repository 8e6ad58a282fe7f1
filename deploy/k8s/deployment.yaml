# Three icedem servers on one PostgreSQL job store. Any server answers for any job
# (the jobs live in the store), so the Service balances freely; a server that dies
# leaves its running jobs to the others once their lease expires (docs/storage.md).
apiVersion: apps/v1
kind: Deployment
metadata:
  name: icedem
  labels:
    app.kubernetes.io/name: icedem
spec:
  replicas: 3
  selector:
    matchLabels:
      app.kubernetes.io/name: icedem
  strategy:
    type: RollingUpdate
    rollingUpdate:
      maxUnavailable: 1
      maxSurge: 1
  template:
    metadata:
      labels:
        app.kubernetes.io/name: icedem
      annotations:
        prometheus.io/scrape: "true"
        prometheus.io/port: "8080"
        prometheus.io/path: /metrics
    spec:
      # SIGTERM: ready turns 503 at once, in-flight requests finish, running jobs go
      # back to the queue for the other pods.
      terminationGracePeriodSeconds: 40
      securityContext:
        runAsNonRoot: true
        runAsUser: 10001
        runAsGroup: 10001
        seccompProfile:
          type: RuntimeDefault
      containers:
        - name: icedem
          image: icedem:0.1.0
          imagePullPolicy: IfNotPresent
          # The image's entrypoint is `icedem serve --host 0.0.0.0 --port 8080`.
          # $(VAR) is expanded by Kubernetes from the env below. The store's URL is
          # not an argument: icedem reads ICEDEM_STORE itself, so the password stays out
          # of the process list.
          args:
            - --server-id
            - $(POD_NAME)
            - --tokens
            - /etc/icedem/tokens.json
            - --workers
            - "2"
          env:
            - name: ICEDEM_STORE
              valueFrom:
                secretKeyRef:
                  name: icedem-database
                  key: url
            - name: POD_NAME
              valueFrom:
                fieldRef:
                  fieldPath: metadata.name
          ports:
            - name: http
              containerPort: 8080
          readinessProbe:
            httpGet:
              path: /v1/health/ready
              port: http
            periodSeconds: 5
            timeoutSeconds: 2
            failureThreshold: 2
          livenessProbe:
            httpGet:
              path: /v1/health/live
              port: http
            initialDelaySeconds: 10
            periodSeconds: 10
            timeoutSeconds: 3
            failureThreshold: 3
          resources:
            # Two workers; a job's estimated peak is at most 1 GiB (--max-job-memory-bytes).
            requests:
              cpu: "2"
              memory: 1Gi
            limits:
              cpu: "2"
              memory: 3Gi
          securityContext:
            allowPrivilegeEscalation: false
            readOnlyRootFilesystem: true
            capabilities:
              drop: ["ALL"]
          volumeMounts:
            - name: tokens
              mountPath: /etc/icedem
              readOnly: true
            - name: tmp
              mountPath: /tmp
      volumes:
        - name: tokens
          secret:
            secretName: icedem-tokens
        - name: tmp
          emptyDir: {}
