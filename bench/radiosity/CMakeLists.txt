# bench_radiosity: the Cornell box (open front, published geometry) at about 10^3, 10^4 and 10^5
# elements, solved to a residual of 1 % by progressive refinement (shooting) and by hierarchical
# radiosity with its leaves matched to the element count: medians of several runs on 2 threads,
# and the growth exponents of time against n. Prints a table; no peer, no CI gate.
add_executable(bench_radiosity main.cpp)
target_link_libraries(bench_radiosity PRIVATE isolab_radiosity_core isolab_warnings)
