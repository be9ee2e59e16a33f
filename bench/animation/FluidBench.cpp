// bench_animation --only fluid: the fluid solvers' steps per second (in progress).
#include <cstdio>

namespace isolab::bench {

void runFluidBench(int runs) { std::printf("fluid: %d runs (the fluid section is being written)\n", runs); }

}  // namespace isolab::bench
