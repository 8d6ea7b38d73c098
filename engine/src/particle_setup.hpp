#pragma once
// From what a user gives (an IC file, plain arrays, a Config) to what the solver takes.
#include <sphtask/engine.hpp>

#include "io/ic_reader.hpp"
#include "tasks/solver/hydro_solver.hpp"

namespace sphtask::detail {

// Validated arrays as an io::InitialConditions (the same checks as a file gets); throws input_error.
io::InitialConditions ic_from_arrays(const ParticleArrays& arrays);

// The initial particles of a validated IC (its arrays move in).
tasks::InitialParticles particles_from_ic(io::InitialConditions ic);

// Throws input_error, naming the parameter, for settings outside their range.
tasks::HydroParams hydro_params(const Config& config, int dimension, const std::array<double, 3>& box,
                                double time);

// Every parameter as "Section:key" and its YAML text (parameters.cpp).
std::vector<std::pair<std::string, std::string>> parameter_values(const Scene& scene);
// A scene from the YAML of to_yaml() (parameters.cpp); source names it in messages.
Scene scene_from_yaml(const std::string& text, const std::string& source);

}  // namespace sphtask::detail
