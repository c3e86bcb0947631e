// Shape (Ch. 8): the effective sphere diameter of a cylinder or disk tracer, so that shape
// segregation is treated as size segregation. Methods as in src/physics.md §3.
#pragma once
#include <string>
#include <vector>

namespace segflow {

// All method names, the default first.
const std::vector<std::string>& shape_method_names();
const std::string& default_shape_method();  // "2d-flowing", the thesis' proposal
std::string shape_method_doc(const std::string& method);

// Effective sphere diameter (m) of a cylinder of diameter D_c and length L_c (m).
// Throws InputError for an unknown method or non-positive dimensions.
double effective_sphere_diameter(double D_c, double L_c, const std::string& method);

// A projected area A (m^2) as the diameter of the circle of that area: sqrt(4 A / pi).
double area_equivalent_diameter(double area);

}  // namespace segflow
