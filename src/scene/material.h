// Material: the Phong coefficients of a surface. Colours are linear RGB in 0..1.
#pragma once

#include <string>

#include "math/vec3.h"

namespace rt {

struct Material {
  std::string name = "default";
  Color color{0.8, 0.8, 0.8};  // diffuse (and ambient) reflectance
  double ambient = 0.1;        // k_a
  double diffuse = 0.9;        // k_d
  double specular = 0.0;       // k_s (the highlight takes the light's colour)
  double shininess = 32.0;     // Phong exponent
};

}  // namespace rt
