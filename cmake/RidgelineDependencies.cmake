# Third-party packages, all from Debian (see scripts/setup.sh). Project code sees
# them only through the imported targets defined or found here.
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
# The sanitizer presets: clang leaves Eigen's fixed-size kernels (a 4x4 times
# 4x1 product, a quaternion rotation) out of line under ASan and TSan; the
# product's calls alone took 8.5 % of a rare-event test. always_inline gives
# the inlining -O3 does unasked (docs/reliability.md, Sanitizers).
option(RIDGELINE_EIGEN_ALWAYS_INLINE "Inline Eigen's EIGEN_STRONG_INLINE functions always (the sanitizer presets)" OFF)
if(RIDGELINE_EIGEN_ALWAYS_INLINE)
  target_compile_definitions(Eigen3::Eigen INTERFACE "EIGEN_STRONG_INLINE=__attribute__((always_inline)) inline")
endif()
find_package(nlohmann_json 3.11 REQUIRED)
find_package(TBB REQUIRED)
find_package(octomap REQUIRED)

# Debian's Bullet ships a config file without imported targets, plus a
# double-precision build (-float64). Ridgeline uses the double-precision one
# so that exact geometric queries hold to 1e-6 m.
find_package(Bullet REQUIRED CONFIG)
set(_bullet_libdir "${BULLET_ROOT_DIR}/${BULLET_LIBRARY_DIRS}")
add_library(Ridgeline::Bullet INTERFACE IMPORTED)
foreach(_lib BulletCollision LinearMath)
  find_library(RIDGELINE_${_lib}_LIBRARY NAMES ${_lib}-float64 PATHS "${_bullet_libdir}" REQUIRED NO_DEFAULT_PATH)
  target_link_libraries(Ridgeline::Bullet INTERFACE "${RIDGELINE_${_lib}_LIBRARY}")
endforeach()
target_include_directories(Ridgeline::Bullet SYSTEM INTERFACE "${BULLET_ROOT_DIR}/${BULLET_INCLUDE_DIR}")
target_compile_definitions(Ridgeline::Bullet INTERFACE BT_USE_DOUBLE_PRECISION)

# OctoMap's exported targets carry no namespace; wrap them so includes are SYSTEM.
add_library(Ridgeline::OctoMap INTERFACE IMPORTED)
target_link_libraries(Ridgeline::OctoMap INTERFACE octomap octomath)

# World: real terrain (DEM rasters) through GDAL; PNG previews through libpng.
find_package(GDAL REQUIRED)
find_package(PNG REQUIRED)
