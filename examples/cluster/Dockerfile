# An image for k8s-sweep.yaml: the scriber binary and the repository's examples. Build it
# from the repository root:
#
#   docker build -f examples/cluster/Dockerfile -t scriber:latest .
FROM rust:1-bookworm AS build
WORKDIR /src
COPY . .
RUN cargo build --release -p scriber-cli

FROM debian:bookworm-slim
COPY --from=build /src/target/release/scriber /usr/local/bin/scriber
COPY examples /scriber/examples
WORKDIR /scriber
ENTRYPOINT ["scriber"]
