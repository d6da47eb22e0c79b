// Stand-in for Flightmare's flightlib/sensors/rgb_camera.hpp. The real header
// needs OpenCV (opencv2/core, opencv2/highgui), so this one is needed only where
// OpenCV is not installed; compare.sh always builds with it, so every machine
// compiles the same code. It is a forward declaration: Quadrotor only holds a
// std::vector<std::shared_ptr<RGBCamera>> (empty unless addRGBCamera is called),
// and shared_ptr does not need the complete type, so this is enough to compile
// objects/quadrotor.cpp. No camera code is on the path of Quadrotor::run(cmd, dt),
// so this header replaces nothing the benchmark times.
#pragma once
namespace flightlib {
class RGBCamera;
}  // namespace flightlib
