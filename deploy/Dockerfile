# flapsynth's container image: the binary, built from this repository, in a slim Debian.
#
#   docker build -f deploy/Dockerfile -t flapsynth:0.1.0 .
#   docker run --rm -v "$PWD:/data" flapsynth:0.1.0 run problems/seed003_single_crank.toml --out reports
#
# The build needs only the Rust toolchain (no system libraries); --locked builds exactly the
# versions in Cargo.lock.
ARG RUST_VERSION=1.95
ARG DEBIAN_RELEASE=bookworm

FROM rust:${RUST_VERSION}-slim-${DEBIAN_RELEASE} AS build
WORKDIR /src
# The manifest declares the benches by name, so they come too, and every target it names is
# there; tests and examples are found by their folders and are not needed for the binary.
COPY Cargo.toml Cargo.lock ./
COPY benches benches
COPY src src
RUN cargo build --release --locked --bin flapsynth

FROM debian:${DEBIAN_RELEASE}-slim
COPY --from=build /src/target/release/flapsynth /usr/local/bin/flapsynth
# A user of its own; the Kubernetes manifests run as this uid with the volume's group set to it.
RUN useradd --uid 10001 --user-group --no-create-home --home-dir /data flapsynth \
    && mkdir /data && chown flapsynth:flapsynth /data
USER 10001:10001
WORKDIR /data
ENTRYPOINT ["flapsynth"]
CMD ["--help"]
