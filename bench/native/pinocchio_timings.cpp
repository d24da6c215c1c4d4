// Pinocchio side of the arcbiped-vs-Pinocchio comparison: the same methodology as
// `cargo run --release -p biped-dyn --example dynamics_timings [BATCHES CALLS]`
// (crates/biped-dyn/examples/dynamics_timings.rs) and
// `cargo run --release -p arc-core --example urdf_timings URDF BASE [BATCHES CALLS]`
// (crates/arc-core/examples/urdf_timings.rs) on the same 256 LCG states
// (crates/biped-dyn/src/timing.rs, `bench_states`, generalised to n coordinates):
//   per operation: one warm-up batch, then BATCHES batches of CALLS calls cycling over the
//   256 states; the reported figure is the median over batches of ns per call.
//
// Usage: pinocchio_timings URDF [BATCHES CALLS] [--joints NAME,...] [--free-flyer] [--ops OP,...]
//   --joints: arcbiped's q order by joint name; the states are drawn in that order (n = the
//     number of names) and mapped into Pinocchio's q and v by name (a continuous joint's q
//     entry θ becomes (cos θ, sin θ)). Without it the states are in Pinocchio's own order and
//     every joint must have nq = nv = 1 (the biped).
//   --free-flyer: the root is Pinocchio's free-flyer joint; the first six names must then be
//     arcbiped's floating-base coordinates (x, y, z, yaw, pitch, roll): q gets the position and
//     the quaternion of R = R_z(yaw) R_y(pitch) R_x(roll), v and the accelerations take the
//     six numbers as they are (the cost of these algorithms does not depend on the values).
//   --ops: time only these operations (default: all of kOperations).
// Output: JSON {"unit": ..., "timings": {op: ns}, "model": {...}} on stdout; the model's
// "rnea_state0" is τ of state 0 in the states' order (arcbiped's with --joints).
//
// Each timed operation sits in its own non-inlined `op_*` function, so that under callgrind the
// inclusive cost of `op_<name>` divided by its call count is the instruction count per call
// (the Pinocchio templates are inlined inside it).
//
// Unless PINOCCHIO_ENABLE_TEMPLATE_INSTANTIATION is defined, every Pinocchio algorithm is
// instantiated from the headers in this translation unit, i.e. compiled with this file's flags
// (build.sh: -O3 -DNDEBUG, no -march=native); only the URDF parser comes from
// libpinocchio_parsers.so. With -DPINOCCHIO_ENABLE_TEMPLATE_INSTANTIATION the algorithms are the
// prebuilt instantiations of libpinocchio_default.so (the wheel's own build flags).

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <iostream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <pinocchio/algorithm/aba.hpp>
#include <pinocchio/algorithm/crba.hpp>
#include <pinocchio/algorithm/regressor.hpp>
#include <pinocchio/algorithm/rnea.hpp>
#include <pinocchio/multibody.hpp>
#include <pinocchio/parsers/urdf.hpp>

namespace
{

constexpr int kDefaultBatches = 101;
constexpr int kDefaultCalls = 2048;
constexpr int kStates = 256;

using Vec = Eigen::VectorXd;

struct State
{
  Vec q, qd, qdr, qddr;
};

// Exactly `bench_states` of crates/biped-dyn/src/timing.rs (for n = 9; the same stream for any
// n, as crates/arc-core/examples/urdf_timings.rs draws it): state k is [q, qd, qdr, qddr],
// filled in that order from one LCG stream; q scaled by 0.6, the others by 1.5.
std::vector<State> bench_states(int count, int ndof)
{
  std::uint64_t seed = 0x9E3779B97F4A7C15ULL;
  auto next = [&seed]() {
    seed = seed * 6364136223846793005ULL + 1442695040888963407ULL;
    return (static_cast<double>(seed >> 11) / static_cast<double>(std::uint64_t{1} << 53)) * 2.0
           - 1.0;
  };
  std::vector<State> states(static_cast<std::size_t>(count));
  for (State & s : states)
  {
    std::array<Vec *, 4> parts = {&s.q, &s.qd, &s.qdr, &s.qddr};
    for (std::size_t k = 0; k < parts.size(); ++k)
    {
      parts[k]->resize(ndof);
      const double scale = k == 0 ? 0.6 : 1.5;
      for (int j = 0; j < ndof; ++j)
        (*parts[k])[j] = next() * scale;
    }
  }
  return states;
}

// Keeps the compiler from assuming anything about the pointed-to state (like black_box).
template<typename T>
inline const T * opaque(const T * p)
{
  asm volatile("" : "+r"(p) : : "memory");
  return p;
}

using pinocchio::Data;
using pinocchio::Model;

// ---- the timed operations (noinline: one callgrind function per operation) ----

__attribute__((noinline)) double op_rnea(const Model & m, Data & d, const State & s)
{
  return pinocchio::rnea(m, d, s.q, s.qd, s.qddr)[0];
}

// crba fills the upper triangle only (Pinocchio's documented contract).
__attribute__((noinline)) double op_crba(const Model & m, Data & d, const State & s)
{
  return pinocchio::crba(m, d, s.q)(0, 0);
}

// crba + copy of the strict upper triangle into the lower one: the full symmetric M, as
// arcbiped's mass_matrix_into produces.
__attribute__((noinline)) double op_mass_matrix(const Model & m, Data & d, const State & s)
{
  pinocchio::crba(m, d, s.q);
  d.M.triangularView<Eigen::StrictlyLower>() =
    d.M.transpose().triangularView<Eigen::StrictlyLower>();
  return d.M(1, 0);
}

__attribute__((noinline)) double op_coriolis_matrix(const Model & m, Data & d, const State & s)
{
  return pinocchio::computeCoriolisMatrix(m, d, s.q, s.qd)(0, 1);
}

__attribute__((noinline)) double op_joint_torque_regressor(const Model & m, Data & d, const State & s)
{
  return pinocchio::computeJointTorqueRegressor(m, d, s.q, s.qd, s.qddr)(0, 0);
}

// aba with tau = qddr, the inputs arcbiped's forward_dynamics timing uses.
__attribute__((noinline)) double op_forward_dynamics(const Model & m, Data & d, const State & s)
{
  return pinocchio::aba(m, d, s.q, s.qd, s.qddr)[0];
}

__attribute__((noinline)) double op_nonlinear_effects(const Model & m, Data & d, const State & s)
{
  return pinocchio::nonLinearEffects(m, d, s.q, s.qd)[0];
}

using OpFn = double (*)(const Model &, Data &, const State &);

struct Operation
{
  const char * name;
  OpFn fn;
};

// Names as in arcbiped's reports where the operation corresponds (rnea, mass_matrix,
// coriolis_matrix, forward_dynamics); crba, joint_torque_regressor (n x 10 njoints) and
// nonlinear_effects are Pinocchio's own.
const std::array<Operation, 7> kOperations = {{
  {"rnea", op_rnea},
  {"mass_matrix", op_mass_matrix},
  {"crba", op_crba},
  {"coriolis_matrix", op_coriolis_matrix},
  {"joint_torque_regressor", op_joint_torque_regressor},
  {"forward_dynamics", op_forward_dynamics},
  {"nonlinear_effects", op_nonlinear_effects},
}};

int parse_count(const char * arg, int fallback)
{
  if (arg == nullptr)
    return fallback;
  char * end = nullptr;
  const long value = std::strtol(arg, &end, 10);
  if (end == arg || *end != '\0' || value < 0)
    throw std::invalid_argument(std::string("not a non-negative integer: ") + arg);
  return std::max(1, static_cast<int>(value));
}

std::vector<std::string> split_commas(const std::string & text)
{
  std::vector<std::string> parts;
  std::stringstream stream(text);
  std::string part;
  while (std::getline(stream, part, ','))
    if (!part.empty())
      parts.push_back(part);
  return parts;
}

// Where one coordinate of the states' order lives in Pinocchio's q and v.
struct Coordinate
{
  int idx_q;
  int idx_v;
  int nq; // 1, or 2 for a continuous joint's (cos θ, sin θ)
};

constexpr std::array<const char *, 6> kFloatingNames = {
  "floating_base_x",   "floating_base_y",     "floating_base_z",
  "floating_base_yaw", "floating_base_pitch", "floating_base_roll"};

// The coordinates of `names` (the states' order) in the model; with `free_flyer` the first six
// names are the floating base's, mapped to the free-flyer's v entries 0..5 (q is set apart).
std::vector<Coordinate>
coordinates(const Model & model, const std::vector<std::string> & names, bool free_flyer)
{
  std::vector<Coordinate> out;
  std::vector<bool> covered(static_cast<std::size_t>(model.nv), false);
  for (std::size_t k = 0; k < names.size(); ++k)
  {
    Coordinate c{};
    if (free_flyer && k < kFloatingNames.size())
    {
      if (names[k] != kFloatingNames[k])
        throw std::runtime_error(
          "--free-flyer: name " + std::to_string(k) + " must be " + kFloatingNames[k]);
      c = {-1, static_cast<int>(k), 0};
    }
    else
    {
      const pinocchio::JointIndex id = model.getJointId(names[k]);
      if (id >= static_cast<pinocchio::JointIndex>(model.njoints))
        throw std::runtime_error("no joint named " + names[k] + " in the URDF");
      if (model.nvs[id] != 1)
        throw std::runtime_error("joint " + names[k] + " has nv != 1");
      c = {model.idx_qs[id], model.idx_vs[id], model.nqs[id]};
      if (c.nq != 1 && c.nq != 2)
        throw std::runtime_error("joint " + names[k] + " has nq not in {1, 2}");
    }
    if (covered[static_cast<std::size_t>(c.idx_v)])
      throw std::runtime_error("joint " + names[k] + " given twice");
    covered[static_cast<std::size_t>(c.idx_v)] = true;
    out.push_back(c);
  }
  if (std::find(covered.begin(), covered.end(), false) != covered.end())
    throw std::runtime_error("--joints does not name every degree of freedom of the model");
  return out;
}

// A state in the states' order as Pinocchio's (q, v, v, a).
State to_pinocchio(
  const Model & model, const std::vector<Coordinate> & coords, bool free_flyer, const State & s)
{
  State out{Vec::Zero(model.nq), Vec::Zero(model.nv), Vec::Zero(model.nv), Vec::Zero(model.nv)};
  for (std::size_t k = 0; k < coords.size(); ++k)
  {
    const Coordinate & c = coords[k];
    const Eigen::Index i = static_cast<Eigen::Index>(k);
    if (c.nq == 1)
      out.q[c.idx_q] = s.q[i];
    else if (c.nq == 2)
    {
      out.q[c.idx_q] = std::cos(s.q[i]);
      out.q[c.idx_q + 1] = std::sin(s.q[i]);
    }
    out.qd[c.idx_v] = s.qd[i];
    out.qdr[c.idx_v] = s.qdr[i];
    out.qddr[c.idx_v] = s.qddr[i];
  }
  if (free_flyer)
  {
    const Eigen::Quaterniond quat(
      Eigen::AngleAxisd(s.q[3], Eigen::Vector3d::UnitZ())
      * Eigen::AngleAxisd(s.q[4], Eigen::Vector3d::UnitY())
      * Eigen::AngleAxisd(s.q[5], Eigen::Vector3d::UnitX()));
    out.q.head<3>() = s.q.head<3>();
    out.q.segment<4>(3) = quat.coeffs(); // (x, y, z, w), Pinocchio's order
  }
  return out;
}

std::string json_escape(const std::string & s)
{
  std::string out;
  for (const char c : s)
  {
    if (c == '"' || c == '\\')
      out += '\\';
    out += c;
  }
  return out;
}

} // namespace

int main(int argc, char ** argv)
{
  try
  {
    std::vector<const char *> positional;
    std::vector<std::string> names;
    std::vector<std::string> ops;
    bool free_flyer = false;
    for (int k = 1; k < argc; ++k)
    {
      const std::string arg = argv[k];
      if ((arg == "--joints" || arg == "--ops") && k + 1 < argc)
        (arg == "--joints" ? names : ops) = split_commas(argv[++k]);
      else if (arg == "--free-flyer")
        free_flyer = true;
      else
        positional.push_back(argv[k]);
    }
    if (positional.empty() || positional.size() > 3 || (free_flyer && names.empty()))
    {
      std::cerr << "usage: " << argv[0]
                << " URDF [BATCHES CALLS] [--joints NAME,...] [--free-flyer] [--ops OP,...]\n"
                   "  (--free-flyer needs --joints)\n";
      return 2;
    }
    const int batches = parse_count(positional.size() > 1 ? positional[1] : nullptr, kDefaultBatches);
    const int calls = parse_count(positional.size() > 2 ? positional[2] : nullptr, kDefaultCalls);

    Model model;
    if (free_flyer)
      pinocchio::urdf::buildModel(positional[0], pinocchio::JointModelFreeFlyer(), model);
    else
      pinocchio::urdf::buildModel(positional[0], model); // fixed base: the root link is not jointed
    Data data(model);
    std::vector<State> states;
    std::vector<Coordinate> coords;
    if (names.empty())
    {
      if (model.nq != model.nv)
        throw std::runtime_error("expected nq == nv (revolute joints only) without --joints");
      states = bench_states(kStates, model.nv);
    }
    else
    {
      coords = coordinates(model, names, free_flyer);
      for (const State & s : bench_states(kStates, static_cast<int>(names.size())))
        states.push_back(to_pinocchio(model, coords, free_flyer, s));
    }
    for (const std::string & op : ops)
      if (std::none_of(kOperations.begin(), kOperations.end(), [&op](const Operation & o) {
            return op == o.name;
          }))
        throw std::runtime_error("unknown operation " + op);

    std::vector<std::string> entries;
    for (const Operation & op : kOperations)
    {
      if (!ops.empty() && std::find(ops.begin(), ops.end(), op.name) == ops.end())
        continue;
      std::vector<double> per_call;
      per_call.reserve(static_cast<std::size_t>(batches));
      for (int batch = 0; batch <= batches; ++batch)
      {
        const auto start = std::chrono::steady_clock::now();
        double acc = 0.0;
        for (int k = 0; k < calls; ++k)
          acc += op.fn(model, data, *opaque(&states[static_cast<std::size_t>(k % kStates)]));
        asm volatile("" : : "r"(&acc) : "memory");
        const auto stop = std::chrono::steady_clock::now();
        if (batch > 0)
        {
          const double ns =
            static_cast<double>(
              std::chrono::duration_cast<std::chrono::nanoseconds>(stop - start).count());
          per_call.push_back(ns / calls);
        }
      }
      std::sort(per_call.begin(), per_call.end());
      char buf[128];
      std::snprintf(buf, sizeof buf, "    \"%s\": %.1f", op.name, per_call[per_call.size() / 2]);
      entries.emplace_back(buf);
    }

    // Model description and a value check (tau of state 0) for the comparison script.
    const State & s0 = states[0];
    const Vec tau0 = pinocchio::rnea(model, data, s0.q, s0.qd, s0.qddr);
    std::ostringstream joints, tau;
    tau.precision(17);
    for (pinocchio::JointIndex j = 1; j < static_cast<pinocchio::JointIndex>(model.njoints); ++j)
      joints << (j > 1 ? ", " : "") << '"' << json_escape(model.names[j]) << ":"
             << json_escape(model.joints[j].shortname()) << '"';
    for (int j = 0; j < tau0.size(); ++j)
      tau << (j > 0 ? ", " : "")
          << tau0[coords.empty() ? j : coords[static_cast<std::size_t>(j)].idx_v];

    std::ostringstream json;
    json << "{\n  \"unit\": \"ns per call (median of " << batches << " batches of " << calls
         << ")\",\n  \"timings\": {\n";
    for (std::size_t i = 0; i < entries.size(); ++i)
      json << entries[i] << (i + 1 < entries.size() ? ",\n" : "\n");
    json << "  },\n  \"model\": {\n    \"pinocchio\": \"" << PINOCCHIO_VERSION << "\",\n"
         << "    \"eigen\": \"" << EIGEN_WORLD_VERSION << '.' << EIGEN_MAJOR_VERSION << '.'
         << EIGEN_MINOR_VERSION << "\",\n"
#ifdef PINOCCHIO_ENABLE_TEMPLATE_INSTANTIATION
         << "    \"algorithms\": \"prebuilt libpinocchio_default instantiations\",\n"
#else
         << "    \"algorithms\": \"header-only, compiled in this binary\",\n"
#endif
         << "    \"nq\": " << model.nq << ",\n    \"nv\": " << model.nv
         << ",\n    \"joints\": [" << joints.str() << "],\n    \"rnea_state0\": [" << tau.str()
         << "]\n  }\n}\n";
    std::cout << json.str();
    return 0;
  }
  catch (const std::exception & e)
  {
    std::cerr << "pinocchio_timings: " << e.what() << '\n';
    return 1;
  }
}
