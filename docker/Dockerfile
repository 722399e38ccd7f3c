# syntax=docker/dockerfile:1
#
# The `hydrotwin` service image. Build from the repository root:
#   docker build -f docker/Dockerfile -t hydrotwin .

ARG RUST_VERSION=1.95
ARG DEBIAN_RELEASE=bookworm

# ---- build stage: the release binary ----------------------------------------
FROM rust:${RUST_VERSION}-slim-${DEBIAN_RELEASE} AS builder
WORKDIR /src
COPY Cargo.toml Cargo.lock rustfmt.toml ./
COPY core ./core
COPY services ./services
COPY migrations ./migrations
# Cache mounts keep the crate registry and the build directory between builds;
# the binary is copied out of the cached target directory before the step ends.
RUN --mount=type=cache,target=/usr/local/cargo/registry \
    --mount=type=cache,target=/usr/local/cargo/git \
    --mount=type=cache,target=/src/target \
    cargo build --release --locked -p hydrotwin-service --bin hydrotwin \
 && install -D -m 0755 target/release/hydrotwin /out/hydrotwin

# ---- runtime stage: slim Debian, non-root ------------------------------------
FROM debian:${DEBIAN_RELEASE}-slim AS runtime
# ca-certificates for TLS to external services, curl for the health check.
RUN apt-get update \
 && apt-get install -y --no-install-recommends ca-certificates curl \
 && rm -rf /var/lib/apt/lists/* \
 && groupadd --system --gid 10001 hydrotwin \
 && useradd --system --uid 10001 --gid hydrotwin --home-dir /var/lib/hydrotwin --create-home --shell /usr/sbin/nologin hydrotwin
COPY --from=builder /out/hydrotwin /usr/local/bin/hydrotwin
COPY --from=builder /src/migrations /usr/share/hydrotwin/migrations

USER hydrotwin:hydrotwin
WORKDIR /var/lib/hydrotwin
# The embedded SQLite database (the default storage) and run recordings.
VOLUME ["/var/lib/hydrotwin"]
EXPOSE 8080

# The service finishes in-flight requests on SIGTERM and leaves jobs resumable.
STOPSIGNAL SIGTERM
HEALTHCHECK --interval=30s --timeout=3s --start-period=20s --retries=3 \
  CMD curl -fsS http://127.0.0.1:8080/healthz || exit 1

ENTRYPOINT ["hydrotwin"]
CMD ["serve", "--addr", "0.0.0.0:8080", "--database", "sqlite:///var/lib/hydrotwin/hydrotwin.db"]
