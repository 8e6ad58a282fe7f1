# icedem in a container: Debian 12, built in one stage, run in another as a non-root
# user. From the repository root (BuildKit reads deploy/Dockerfile.dockerignore):
#   docker build -f deploy/Dockerfile -t icedem:0.1.0 .
#   docker run --rm -p 8080:8080 icedem:0.1.0 --db :memory:
# Not built on the machine where this file was written (it has no container engine):
# deploy/README.md says what has been run and what has not.

# ---- build: the release preset, packaged as the .deb (CPack) the runtime installs ----
FROM debian:12 AS build
WORKDIR /src
COPY scripts/setup.sh scripts/setup.sh
RUN scripts/setup.sh && rm -rf /var/lib/apt/lists/*
COPY . .
RUN cmake --preset release -DICEDEM_BUILD_TESTS=OFF -DICEDEM_BUILD_BENCH=OFF \
 && cmake --build --preset release -j"$(nproc)" --target package \
 && mkdir /out && cp build/release/icedem_*.deb /out/

# ---- runtime: the package and its shared libraries, nothing to build with ----
FROM debian:12-slim
COPY --from=build /out/ /tmp/deb/
# apt resolves the package's Depends (libsqlite3-0, libssl3, libpq5, libstdc++6);
# curl is for the HEALTHCHECK.
RUN apt-get update \
 && apt-get install -y --no-install-recommends /tmp/deb/icedem_*.deb curl ca-certificates \
 && rm -rf /var/lib/apt/lists/* /tmp/deb \
 && useradd --system --uid 10001 --home-dir /var/lib/icedem --create-home \
            --shell /usr/sbin/nologin icedem
USER 10001:10001
WORKDIR /var/lib/icedem
EXPOSE 8080
# Live, not ready: a database outage is no reason for the engine to restart the
# container (the balancer uses /v1/health/ready for that).
HEALTHCHECK --interval=10s --timeout=3s --start-period=10s --retries=3 \
  CMD curl -fsS -o /dev/null http://127.0.0.1:8080/v1/health/live || exit 1
# SIGTERM lets in-flight requests finish and gives running jobs back to the queue.
STOPSIGNAL SIGTERM
ENTRYPOINT ["/usr/bin/icedem", "serve", "--host", "0.0.0.0", "--port", "8080"]
# Without arguments: an SQLite store in the (unshared) home directory. Compose and
# Kubernetes give --store postgresql://... and --tokens or --insecure-no-auth.
CMD ["--db", "/var/lib/icedem/icedem.db", "--insecure-no-auth"]
