# sonarsimd as a service on Debian 12: rendering on CPU (Mesa llvmpipe), or
# on an NVIDIA GPU through EGL when the container runtime provides the
# driver. From the repository root:
#   docker build -f docker/Dockerfile -t sonarsim .
#   docker run --rm -p 127.0.0.1:4750:4750 sonarsim
# The build runs the scripts `make` runs (docker/apt-deps.sh, `make
# install`), so CI's `make test` proves them without a Docker engine;
# tests/integration/python/test_docker_files.py checks every path this file names.

FROM debian:bookworm-slim AS build
WORKDIR /src
# The packages before the sources, so that a source change keeps this layer.
COPY docker/apt-deps.sh docker/debian-packages.txt docker/
RUN docker/apt-deps.sh docker/debian-packages.txt
COPY . .
RUN make install BUILD=/build PREFIX=/opt/sonarsim
# The Python client, for the HEALTHCHECK and for client containers. Its
# venv runs in the runtime stage, whose python3 is the same /usr/bin/python3.
RUN python3 -m venv /opt/sonarsim/venv \
 && /opt/sonarsim/venv/bin/pip install --no-cache-dir clients/python \
 && ln -s /opt/sonarsim/venv/bin/sonarsim /opt/sonarsim/bin/sonarsim

FROM debian:bookworm-slim AS runtime
WORKDIR /opt/sonarsim
COPY docker/apt-deps.sh docker/debian-runtime-packages.txt docker/
RUN docker/apt-deps.sh docker/debian-runtime-packages.txt \
 && rm -rf /var/lib/apt/lists/*
# GLVND finds a vendor's EGL library through such a file, and the NVIDIA
# container runtime mounts the library but not always the file. Without
# the driver GLVND skips it, and Mesa renders.
COPY docker/10_nvidia.json /usr/share/glvnd/egl_vendor.d/10_nvidia.json
COPY --from=build /opt/sonarsim /opt/sonarsim
# The default config: the demo scene. A volume at /config replaces it.
COPY --from=build /opt/sonarsim/share/sonarsim/scenes/demo_fls/ /config/
# Not root. dialout owns serial ports on Debian (--device /dev/ttyUSB0);
# the home holds Mesa's shader cache; /recordings is for client containers.
RUN useradd --system --uid 10001 --user-group --groups dialout --create-home --shell /usr/sbin/nologin sonarsim \
 && install -d -o sonarsim -g sonarsim /recordings
USER sonarsim
ENV PATH=/opt/sonarsim/bin:$PATH
EXPOSE 4750
# 127.0.0.1 inside a container is the container's own loopback, which
# neither the host nor other containers reach: serve on all of its
# interfaces. The daemon counts that as remote and refuses it without
# --allow-remote; who may reach it is the port mapping's choice
# (-p 127.0.0.1:4750:4750 keeps it to the host). In the ENTRYPOINT, so
# the HEALTHCHECK's address holds whatever arguments replace CMD.
ENTRYPOINT ["sonarsimd", "--listen", "tcp://0.0.0.0:4750", "--allow-remote"]
CMD ["--config", "/config/sonar.yaml"]
# Scene loading and shader compilation on CPU take seconds: the start
# period allows for them. The client's own timeout (30 s) is longer than
# Docker's, which decides.
HEALTHCHECK --interval=10s --timeout=10s --start-period=60s --retries=3 \
  CMD ["sonarsim", "info", "tcp://127.0.0.1:4750"]
