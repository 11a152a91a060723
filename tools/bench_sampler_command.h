#pragma once
/// `tessera bench sampler`: ns per sample dimension for every sampler, and
/// optionally the render time of a scene per sampler as a ratio to
/// `independent`. argv starts after "bench sampler".
namespace tessera::cli {

int run_bench_sampler(int argc, char** argv);

}  // namespace tessera::cli
