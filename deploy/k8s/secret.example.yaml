# The database URL (and the bearer tokens file) as Secrets. An example: make the real
# ones outside the repository, e.g.
#   kubectl create secret generic icedem-database \
#     --from-literal=url='postgresql://icedem:PASSWORD@postgres.example:5432/icedem?sslmode=require'
#   kubectl create secret generic icedem-tokens --from-file=tokens.json
# (tokens.json: entries from `icedem token new NAME`, docs/api.md).
apiVersion: v1
kind: Secret
metadata:
  name: icedem-database
  labels:
    app.kubernetes.io/name: icedem
type: Opaque
stringData:
  url: postgresql://icedem:CHANGE-ME@postgres:5432/icedem
---
apiVersion: v1
kind: Secret
metadata:
  name: icedem-tokens
  labels:
    app.kubernetes.io/name: icedem
type: Opaque
stringData:
  tokens.json: |
    []
