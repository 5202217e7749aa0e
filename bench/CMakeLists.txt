# micro-benchmarks (Google Benchmark)
