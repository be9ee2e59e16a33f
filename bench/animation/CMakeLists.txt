# bench_animation: the animation plugin's cloth and skinning side by side with peers (issue 15,
# "Speed"): a 100 x 100 cloth, steps per second of our position-based integrator on 1 and 2 threads
# against Bullet's single-threaded soft bodies (btSoftRigidDynamicsWorld, btSoftBodyHelpers::CreatePatch)
# at the same step, iteration count, springs, masses, gravity and pins, our implicit integrator on 1
# and 2 threads for reference; and skinning of a
# 10^5-vertex mesh per frame (LBS and DQS on 1 and 2 threads) against a plain single-threaded LBS
# written with Eigen. Built only when Bullet is found (Debian's libbullet-dev; scripts/setup --peers),
# through pkg-config: Bullet's CMake config gives paths relative to BULLET_ROOT_DIR. The
# double-precision build (bullet-float64.pc, BT_USE_DOUBLE_PRECISION) by default, as Isolab's cloth
# is double; ISOLAB_BENCH_BULLET_FLOAT=ON takes Bullet's default single-precision build instead.
option(ISOLAB_BENCH_BULLET_FLOAT "bench_animation: Bullet's single-precision build (bullet.pc) instead of bullet-float64.pc" OFF)
if(ISOLAB_BENCH_BULLET_FLOAT)
  set(isolab_bullet_module bullet)
else()
  set(isolab_bullet_module bullet-float64)
endif()
find_package(PkgConfig QUIET)
if(PkgConfig_FOUND)
  pkg_check_modules(ISOLAB_BULLET QUIET IMPORTED_TARGET ${isolab_bullet_module})
endif()
if(NOT ISOLAB_BULLET_FOUND)
  message(STATUS "bench_animation: Bullet (pkg-config ${isolab_bullet_module}) not found, not built (scripts/setup --peers installs libbullet-dev)")
  return()
endif()
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
add_executable(bench_animation AnimationBench.cpp FluidBench.cpp)
target_compile_definitions(bench_animation PRIVATE ISOLAB_BENCH_BULLET_MODULE="${isolab_bullet_module}")
target_link_libraries(bench_animation PRIVATE isolab_animation_core PkgConfig::ISOLAB_BULLET Eigen3::Eigen isolab_warnings)
