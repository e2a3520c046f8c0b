// The simulation model: the immutable, SI, ship-frame description that the right-hand side
// runs on, assembled once from a Ship. It holds the rigid-body and added mass about the
// centre of gravity, the chosen force models with their constants, and the hydrostatic
// equilibrium at rest.
#pragma once

#include <memory>
#include <string>

#include "dissel/core/ship.h"
#include "dissel/dynamics/state.h"
#include "dissel/forces/hull_models.h"

namespace dissel {

struct SimulationModel {
  Ship ship;                       // as read; geometry in the hull frame
  Eigen::Vector3d cog_hull_m;      // centre of gravity in the hull frame
  double mass_kg = 0.0;
  Eigen::Vector3d inertia_kg_m2;   // Ixx, Iyy, Izz about the centre of gravity
  Matrix6d rigid_body_mass;        // M_RB
  Matrix6d added_mass;             // A, about the centre of gravity
  Matrix6d mass_matrix_inverse;    // (M_RB + A)^-1
  HullModel hull_model;
  ModelParameters<double> parameters;  // the ship file's constants
  // Rest condition in calm water: earth z of the centre of gravity, heel and trim.
  double rest_cog_z_m = 0.0;
  double rest_heel_rad = 0.0;
  double rest_trim_rad = 0.0;
  double rest_volume_m3 = 0.0;
  // The linear damping of (heave w, roll p, pitch q) about G [N s/m, N s, N m s] that the
  // right-hand side applies as -linear_damping (w, p, q): on the diagonal the declared terms
  // (roll b1 plus the declared fractions of critical damping, evaluated at rest; ship.h), plus
  // radiation_damping.
  Eigen::Matrix3d linear_damping = Eigen::Matrix3d::Zero();
  // The computed wave-radiation damping (forces.radiation_damping, hydro/radiation_damping.h)
  // in (heave w, roll p, pitch q) about G [N s/m, N s, N m s]: term (i, j) at the frequency
  // sqrt(omega_i omega_j) of the two modes' natural frequencies; zero with "none".
  Eigen::Matrix3d radiation_damping = Eigen::Matrix3d::Zero();
  // Undamped natural frequencies of heave, roll and pitch at rest [rad/s] (spec methods.md):
  // sqrt(C / (M + A)) with the rest stiffness; 0 where the stiffness is not positive.
  Eigen::Vector3d natural_frequency_rad_s = Eigen::Vector3d::Zero();
  // With forces.rudder.inflow_angle "hull_flow": per rudder, the hull-frame x of the stern
  // profile at its depth (DisselHullData::rudder_trailing_edge_x_m); empty otherwise.
  std::vector<double> rudder_trailing_edge_x_m;
};

// Throws InputError (naming the ship file) for a ship the simulator cannot run, for example
// a hull model that is not registered or a rudder model that needs data the file lacks.
SimulationModel build_simulation_model(const Ship& ship);

// The placement of the hull frame at rest in calm water (heel, trim and sinkage of the
// equilibrium; the centre of gravity above earth x = y = 0).
Placement<double> rest_placement(const SimulationModel& model);

// The initial state at rest in calm water, moving ahead at `speed_m_s` on heading `heading_rad`.
StateVector<double> rest_state(const SimulationModel& model, double speed_m_s, double heading_rad);

}  // namespace dissel
