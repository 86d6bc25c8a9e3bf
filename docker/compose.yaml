# The daemon and an example client beside it:
#   docker compose -f docker/compose.yaml up --build
# The client waits until the daemon is healthy (the image's HEALTHCHECK:
# `sonarsim-service health`), records 30 frames of the demo and exits; then
#   docker cp "$(docker compose -f docker/compose.yaml ps -aq client)":/recordings/demo_fls.ssrec .
#   sonarsim view --recording demo_fls.ssrec --out demo_fls.mp4
# Relative paths are the compose file's folder's. It runs on Compose v1.29
# (Debian 12's docker-compose) as on v2, so it has no top-level `name:`,
# which v1 refuses: the project is named by COMPOSE_PROJECT_NAME in the
# folder's .env, or by -p. SONARSIM_PORT moves the host's port (default 4750).

# Each service names its image's build (a target of the one Dockerfile), so
# that neither tries to pull it from a registry.
services:
  sonarsimd:
    build:
      context: ..
      dockerfile: docker/Dockerfile
    image: sonarsim
    volumes:
      # the scene: its config and world, read-only at the image's /config
      - ../scenes/demo_fls:/config:ro
    ports:
      # the host's loopback only; other containers reach it as sonarsimd:4750
      - "127.0.0.1:${SONARSIM_PORT:-4750}:4750"

  client:
    # the Python client's image: its ENTRYPOINT is `sonarsim`
    build:
      context: ..
      dockerfile: docker/Dockerfile
      target: client
    image: sonarsim-client
    depends_on:
      sonarsimd:
        condition: service_healthy
    command: ["record", "tcp://sonarsimd:4750", "/recordings/demo_fls.ssrec", "--frames", "30"]
    volumes:
      - recordings:/recordings

volumes:
  # Created from the image's /recordings, so owned by its sonarsim user.
  recordings:
