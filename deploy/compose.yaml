# PostgreSQL, three icedem servers on it, nginx in front (deploy/nginx/icedem.conf).
# From the repository root:
#   ICEDEM_DB_PASSWORD=... docker compose -f deploy/compose.yaml up --build
#   curl -s http://127.0.0.1:8080/v1/health/ready
# Not run on the machine where it was written (no container engine there); the same
# topology runs in tests/server/multi_server_test.py with Debian's PostgreSQL and nginx.
name: icedem

x-icedem: &icedem
  build:
    context: ..
    dockerfile: deploy/Dockerfile
  image: icedem:0.1.0
  restart: unless-stopped
  depends_on:
    postgres:
      condition: service_healthy
  # The image's entrypoint is `icedem serve --host 0.0.0.0 --port 8080`; it reads the
  # store's URL from ICEDEM_STORE (never an argument: no password in the process list),
  # and the command below adds the server id. No tokens: only nginx is published, and it (or what is in front of it) must
  # authenticate; give --tokens FILE (a mounted secret) to let icedem do it.
  stop_grace_period: 30s
  environment:
    ICEDEM_STORE: postgresql://icedem:${ICEDEM_DB_PASSWORD:?set ICEDEM_DB_PASSWORD}@postgres:5432/icedem

services:
  postgres:
    image: postgres:15-bookworm
    restart: unless-stopped
    environment:
      POSTGRES_USER: icedem
      POSTGRES_DB: icedem
      POSTGRES_PASSWORD: ${ICEDEM_DB_PASSWORD:?set ICEDEM_DB_PASSWORD}
    volumes:
      - pgdata:/var/lib/postgresql/data
    healthcheck:
      test: ["CMD", "pg_isready", "-U", "icedem", "-d", "icedem"]
      interval: 5s
      timeout: 3s
      retries: 10

  icedem-1:
    <<: *icedem
    command: ["--server-id", "icedem-1", "--insecure-no-auth"]
  icedem-2:
    <<: *icedem
    command: ["--server-id", "icedem-2", "--insecure-no-auth"]
  icedem-3:
    <<: *icedem
    command: ["--server-id", "icedem-3", "--insecure-no-auth"]

  nginx:
    image: nginx:1.24-bookworm
    restart: unless-stopped
    depends_on: [icedem-1, icedem-2, icedem-3]
    ports:
      - "8080:8080"
    volumes:
      - ./nginx/icedem.conf:/etc/nginx/nginx.conf:ro

volumes:
  pgdata:
