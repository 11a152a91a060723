# Benchmarks: see README (filled by the performance work).
