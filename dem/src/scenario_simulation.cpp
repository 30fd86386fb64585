// A scenario's engine settings: here, with the engine, so that the scenario library (scenario.cpp)
// knows no Simulation.
#include "siloscope/dem/scenario.hpp"
#include "siloscope/dem/simulation.hpp"

namespace siloscope::dem {

SimulationSettings Scenario::simulation_settings() const {
  SimulationSettings s;
  s.dt = dt;
  s.gravity = Vec3(0, 0, -gravity);
  s.contact = contact;
  s.walls[0] = Wall{WallKind::kFloor, true, 0.0, Vec3::Zero(), mu_floor};
  s.walls[1] = Wall{WallKind::kCylinder, true, silo_radius, Vec3::Zero(), mu_cylinder};
  s.walls[2] = Wall{WallKind::kLid, lid, lid_height, Vec3::Zero(), mu_lid};
  s.skin = skin;
  s.sort_every = sort_every;
  return s;
}

}  // namespace siloscope::dem
