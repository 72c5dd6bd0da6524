# REACT fleet image (deploy/docker/docker-compose*.yml). Built from the repository root:
#   docker build -f deploy/docker/Dockerfile -t react-fleet .
# Stage 1 installs the packages ./react setup installs and builds the Debian package (cpack);
# stage 2 is Debian slim with only that package and the libraries it depends on.
FROM debian:12 AS build
WORKDIR /src
COPY . .
RUN ./react setup && ./react build && cd build && cpack -G DEB

FROM debian:12-slim
COPY --from=build /src/build/react-fleet_*_amd64.deb /tmp/
# The package's postinst creates the user `react`; its sysctl step fails in a container and is
# skipped (the host's settings apply: deploy/systemd/60-react-dds.conf).
RUN apt-get update \
 && apt-get install -y --no-install-recommends /tmp/react-fleet_*_amd64.deb \
 && rm -rf /var/lib/apt/lists/* /tmp/react-fleet_*_amd64.deb \
 && install -d -o react -g react /var/lib/react/run
COPY deploy/docker/config/ /etc/react/docker/
USER react
WORKDIR /var/lib/react
CMD ["react_agent", "--help"]
