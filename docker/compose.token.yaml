# compose.yaml with a shared token (README, Security), given to both
# services as a compose secret:
#   head -c 24 /dev/urandom | base64 > docker/sonarsim-token
#   chgrp 10001 docker/sonarsim-token && chmod 640 docker/sonarsim-token
#   docker compose -f docker/compose.yaml -f docker/compose.token.yaml up --build
# A secret is a bind mount of the host file at /run/secrets/NAME, so the
# images' user must be able to read it: its group, gid 10001, can. The
# HEALTHCHECK (sonarsim-health) needs no token.
services:
  sonarsimd:
    command: ["--config", "/config/sonar.yaml", "--token-file", "/run/secrets/sonarsim_token"]
    secrets: [sonarsim_token]

  client:
    # A fast stream is control: it needs the token.
    command: ["--token-file", "/run/secrets/sonarsim_token",
              "record", "tcp://sonarsimd:4750", "/recordings/demo_fls.ssrec", "--frames", "30", "--mode", "fast"]
    secrets: [sonarsim_token]

secrets:
  sonarsim_token:
    file: ./sonarsim-token
