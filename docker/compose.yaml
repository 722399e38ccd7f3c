# The service on PostgreSQL 16. From this folder:
#   POSTGRES_PASSWORD=change-me docker compose up --build
name: hydrotwin

services:
  postgres:
    image: postgres:16
    environment:
      POSTGRES_USER: hydrotwin
      POSTGRES_DB: hydrotwin
      POSTGRES_PASSWORD: ${POSTGRES_PASSWORD:-hydrotwin-dev}
    volumes:
      - pgdata:/var/lib/postgresql/data
    healthcheck:
      test: ["CMD-SHELL", "pg_isready -U hydrotwin -d hydrotwin"]
      interval: 5s
      timeout: 3s
      retries: 20
    restart: unless-stopped
    # Not published: only the service on the compose network reaches it.

  hydrotwin:
    build:
      context: ..
      dockerfile: docker/Dockerfile
    image: hydrotwin:latest
    command:
      - serve
      - --addr
      - 0.0.0.0:8080
      - --database
      - postgres://hydrotwin:${POSTGRES_PASSWORD:-hydrotwin-dev}@postgres:5432/hydrotwin
    environment:
      RUST_LOG: ${RUST_LOG:-info}
    ports:
      - "${HYDROTWIN_PORT:-8080}:8080"
    volumes:
      - hydrotwin-data:/var/lib/hydrotwin
    depends_on:
      postgres:
        condition: service_healthy
    # Time for graceful shutdown: in-flight requests finish, jobs stay resumable.
    stop_grace_period: 30s
    restart: unless-stopped

volumes:
  pgdata: {}
  hydrotwin-data: {}
