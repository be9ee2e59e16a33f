# bench_load: Isolab's DICOM series reader against ITK's ImageSeriesReader + GDCMImageIO.
add_executable(bench_load main.cpp)
target_link_libraries(bench_load PRIVATE isolab::volume ${ITK_LIBRARIES} isolab_warnings)
target_include_directories(bench_load SYSTEM PRIVATE ${ITK_INCLUDE_DIRS})
