# benchmarks: see issue 6
