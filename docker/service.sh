#!/bin/sh
# The image's ENTRYPOINT (`sonarsim-service serve [ARGS...]`) and HEALTHCHECK
# (`sonarsim-service health`). Both read the one network setting,
# SONARSIM_LISTEN (tcp://HOST:PORT, default tcp://0.0.0.0:4750), so that
# moving the daemon (to another port on a host network, say) moves its
# health check with it.
set -eu
listen=${SONARSIM_LISTEN:-tcp://0.0.0.0:4750}
case "${1:-}" in
serve)
    shift
    # A container's 127.0.0.1 is its own: the default serves its interfaces,
    # which the daemon counts as remote. Who reaches them is the port
    # mapping's choice (-p 127.0.0.1:4750:4750 keeps it to the host).
    exec sonarsimd --listen "$listen" --allow-remote "$@"
    ;;
health)
    # An all-interfaces address is reached here on the loopback.
    url=$(printf '%s\n' "$listen" | sed -e 's#^tcp://0\.0\.0\.0:#tcp://127.0.0.1:#' -e 's#^tcp://\[::\]:#tcp://[::1]:#')
    exec sonarsim-health "$url"
    ;;
*)
    echo "usage: $0 serve [SONARSIMD-ARGUMENTS...] | health" >&2
    exit 2
    ;;
esac
