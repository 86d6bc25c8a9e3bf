# sonarsimd on Debian 12, rendering on CPU (Mesa llvmpipe) or on an NVIDIA
# GPU through EGL when the container runtime provides the driver.
FROM debian:bookworm-slim
COPY docker/debian-packages.txt /tmp/debian-packages.txt
RUN apt-get update \
 && DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends \
      $(sed -e 's/#.*//' /tmp/debian-packages.txt) \
 && rm -rf /var/lib/apt/lists/*
WORKDIR /src
COPY . .
RUN cmake -S . -B /build -G Ninja -DCMAKE_BUILD_TYPE=Release \
 && cmake --build /build \
 && cmake --install /build --prefix /usr/local
EXPOSE 4750
ENTRYPOINT ["sonarsimd"]
# Inside a container the loopback is the container's own: serve on all of
# its interfaces, which the host maps as it chooses.
CMD ["--listen", "tcp://0.0.0.0:4750", "--allow-remote"]
