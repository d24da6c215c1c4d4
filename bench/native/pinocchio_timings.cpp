// Pinocchio side of the arcbiped-vs-Pinocchio comparison: the same methodology as
// `cargo run --release -p biped-dyn --example dynamics_timings [BATCHES CALLS]`
// (crates/biped-dyn/examples/dynamics_timings.rs) on the same 256 LCG states
// (crates/biped-dyn/src/timing.rs, `bench_states`):
//   per operation: one warm-up batch, then BATCHES batches of CALLS calls cycling over the
//   256 states; the reported figure is the median over batches of ns per call.
//
// Usage: pinocchio_timings URDF [BATCHES CALLS]
// Output: JSON {"unit": ..., "timings": {op: ns}, "model": {...}} on stdout.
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
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <iostream>
#include <sstream>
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

// Exactly `bench_states` of crates/biped-dyn/src/timing.rs: state k is [q, qd, qdr, qddr],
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

__attribute__((noinline)) double op_regressor_9x90(const Model & m, Data & d, const State & s)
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

// Names as in arcbiped's report where the operation corresponds (rnea, mass_matrix,
// coriolis_matrix, regressor_9x90, forward_dynamics); crba and nonlinear_effects are extra.
const std::array<Operation, 7> kOperations = {{
  {"rnea", op_rnea},
  {"mass_matrix", op_mass_matrix},
  {"crba", op_crba},
  {"coriolis_matrix", op_coriolis_matrix},
  {"regressor_9x90", op_regressor_9x90},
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
    if (argc < 2 || argc > 4)
    {
      std::cerr << "usage: " << argv[0] << " URDF [BATCHES CALLS]\n";
      return 2;
    }
    const int batches = parse_count(argc > 2 ? argv[2] : nullptr, kDefaultBatches);
    const int calls = parse_count(argc > 3 ? argv[3] : nullptr, kDefaultCalls);

    Model model;
    pinocchio::urdf::buildModel(argv[1], model); // fixed base: the root link is not jointed
    if (model.nq != model.nv)
      throw std::runtime_error("expected nq == nv (revolute joints only)");
    Data data(model);
    const std::vector<State> states = bench_states(kStates, model.nv);

    std::vector<std::string> entries;
    for (const Operation & op : kOperations)
    {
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
      tau << (j > 0 ? ", " : "") << tau0[j];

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
