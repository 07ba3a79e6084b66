# Finds every dependency of posesynth; a missing one stops configuration with
# the Debian package that provides it (scripts/install_deps.sh installs all).
macro(posesynth_require package debian_package)
  find_package(${package} ${ARGN} QUIET)
  if(NOT ${package}_FOUND)
    message(FATAL_ERROR
      "posesynth needs ${package}, which was not found. Install it with "
      "'apt-get install ${debian_package}' or run scripts/install_deps.sh.")
  endif()
endmacro()

posesynth_require(Eigen3 libeigen3-dev NO_MODULE)
posesynth_require(Ceres libceres-dev)
posesynth_require(OpenCV libopencv-dev COMPONENTS core imgproc imgcodecs highgui)
posesynth_require(glog libgoogle-glog-dev)
posesynth_require(gflags libgflags-dev)
posesynth_require(nlohmann_json nlohmann-json3-dev)
posesynth_require(nanoflann libnanoflann-dev)
posesynth_require(assimp libassimp-dev)
posesynth_require(meshoptimizer libmeshoptimizer-dev)
posesynth_require(OpenMP libgomp1)
posesynth_require(Torch libtorch-dev)
posesynth_require(ZLIB zlib1g-dev)

find_library(OSMESA_LIBRARIES NAMES OSMesa)
find_path(OSMESA_INCLUDE_DIR GL/osmesa.h)
if(NOT OSMESA_LIBRARIES OR NOT OSMESA_INCLUDE_DIR)
  message(FATAL_ERROR
    "posesynth needs OSMesa (off-screen OpenGL), which was not found. Install "
    "it with 'apt-get install libosmesa6-dev libgl-dev' or run "
    "scripts/install_deps.sh.")
endif()
