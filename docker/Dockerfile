# sonarsimd as a service on Debian 12: rendering on CPU (Mesa llvmpipe), or
# on an NVIDIA GPU through EGL when the container runtime provides the
# driver. From the repository root:
#   docker build -f docker/Dockerfile -t sonarsim .
#   docker run --rm -p 127.0.0.1:4750:4750 sonarsim
# The build runs the scripts `make` runs (docker/apt-deps.sh, `make
# install`); tests/integration/python/test_docker_files.py checks every path
# this file names, and `make docker-test` (tests/integration/docker/) builds
# the image and runs it on a Docker engine.

FROM debian:bookworm-slim AS build
WORKDIR /src
# What the base image holds, which the runtime stage holds too: the runtime
# files it is given leave these packages' files out.
RUN dpkg-query -W -f='${Package}\n' >/base-packages.txt
# The packages before the sources, so that a source change keeps this layer.
COPY docker/apt-deps.sh docker/debian-packages.txt docker/
RUN docker/apt-deps.sh docker/debian-packages.txt
COPY . .
RUN make install BUILD=/build PREFIX=/opt/sonarsim \
 && install -m 755 docker/service.sh /opt/sonarsim/bin/sonarsim-service
# Every file the installed daemon maps when it serves, found by running it
# (each renderer, each mesh format): the runtime stage's libraries.
RUN docker/runtime-files.sh /opt/sonarsim /runtime tests/data/meshes /base-packages.txt
# The Python client, for the client image, without its `view` extra
# (OpenCV). Its venv runs there on the same packages (that stage's list:
# Debian's python3 and NumPy, a third of the wheel's size); pip and
# setuptools go once it is installed.
RUN docker/apt-deps.sh docker/debian-client-packages.txt \
 && python3 -m venv --system-site-packages /opt/sonarsim/venv \
 && /opt/sonarsim/venv/bin/pip install --no-cache-dir clients/python \
 && /opt/sonarsim/venv/bin/python -m pip uninstall -y -q pip setuptools

# What both images start from: a user that is not root, of a fixed uid and
# gid, 10001, that files given to a container (a compose secret, a device)
# can be made readable to. dialout owns serial ports on Debian (--device
# /dev/ttyUSB0); the home holds Mesa's shader cache; /recordings is for
# client containers.
FROM debian:bookworm-slim AS base
RUN groupadd --system --gid 10001 sonarsim \
 && useradd --system --uid 10001 --gid 10001 --groups dialout --create-home --shell /usr/sbin/nologin sonarsim \
 && install -d -o sonarsim -g sonarsim /recordings

# The Python client (`sonarsim info`, `record`, `replay`), apart from the
# daemon, which needs no Python:
#   docker build -f docker/Dockerfile --target client -t sonarsim-client .
#   docker run --rm --network host sonarsim-client info tcp://127.0.0.1:4750
FROM base AS client
COPY docker/apt-deps.sh docker/debian-client-packages.txt docker/
RUN docker/apt-deps.sh docker/debian-client-packages.txt \
 && rm -rf /var/lib/apt/lists/* docker
COPY --from=build /opt/sonarsim/venv /opt/sonarsim/venv
USER sonarsim
WORKDIR /recordings
ENTRYPOINT ["/opt/sonarsim/venv/bin/sonarsim"]
CMD ["--help"]

# The daemon: the default target.
FROM base AS runtime
WORKDIR /opt/sonarsim
# GLVND finds a vendor's EGL library through such a file, and the NVIDIA
# container runtime mounts the library but not always the file. Without
# the driver GLVND skips it, and Mesa renders.
COPY docker/10_nvidia.json /usr/share/glvnd/egl_vendor.d/10_nvidia.json
COPY --from=build /runtime/ /
COPY --from=build /opt/sonarsim/bin /opt/sonarsim/bin
COPY --from=build /opt/sonarsim/share /opt/sonarsim/share
# The default config: the demo scene. A volume at /config replaces it.
COPY --from=build /opt/sonarsim/share/sonarsim/scenes/demo_fls/ /config/
USER sonarsim
# SONARSIM_LISTEN: where the daemon serves, and so where its HEALTHCHECK
# asks (docker/service.sh). On a host network, where 4750 may be taken:
#   docker run --network host -e SONARSIM_LISTEN=tcp://127.0.0.1:4760 sonarsim
ENV PATH=/opt/sonarsim/bin:$PATH SONARSIM_LISTEN=tcp://0.0.0.0:4750
EXPOSE 4750
# In the ENTRYPOINT, so that the listen address holds whatever arguments
# replace CMD.
ENTRYPOINT ["sonarsim-service", "serve"]
CMD ["--config", "/config/sonar.yaml"]
# Scene loading and shader compilation on CPU take seconds: the start
# period allows for them. sonarsim-health's connection has no timeout of
# its own: Docker's decides.
HEALTHCHECK --interval=10s --timeout=10s --start-period=60s --retries=3 \
  CMD ["sonarsim-service", "health"]
