// The hopper in the Open Dynamics Engine (ODE 0.16, double precision): the scene of
// ode_scene.hpp on the rigid-engine base (rigid_engine.hpp), with ODE's error reporting
// turned into a fault of the run. ENGINE.md documents every setting.
#include <csetjmp>
#include <cstdarg>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <string>
#include <utility>

#include "hopslope/engine_fault.hpp"
#include "ode_scene.hpp"

namespace hopslope {
namespace {

// ODE keeps process-wide state that is not thread-safe: the dInitODE2/dCloseODE reference
// count, object creation and destruction, and the random generator dWorldQuickStep uses to
// reorder its rows. Every use of that state takes this one lock (it guards a C library's
// globals, not ours). dWorldStep runs unlocked: each world has its own threading object.
std::mutex& ode_global_mutex() {
  static std::mutex m;
  return m;
}

// ODE reports errors (dError), failed internal checks (dDebug) and warnings (dMessage)
// through three process-wide handlers without context, and aborts after the first two.
// hopslope's handlers write the message into the fault record of the engine whose ODE call
// runs on this thread (engine_fault.hpp) and, after an error, jump back out of that call:
// the run ends with status engine_error. An engine is stepped on the thread that made it.
struct OdeFaults {};

void record(EngineFault* f, const char* kind, int num, const char* msg, va_list ap, bool jump) {
  if (f == nullptr || (jump && f->jump == nullptr)) {
    std::fprintf(stderr, "hopslope: ODE %s %d%s: ", kind, num, jump ? " outside an engine call" : "");
    std::vfprintf(stderr, msg, ap);
    std::fputc('\n', stderr);
    if (jump) std::abort();
    return;
  }
  if (!f->raised) {  // keep the first
    const int n = std::snprintf(f->message, sizeof f->message, "ODE %s %d: ", kind, num);
    if (n > 0 && static_cast<std::size_t>(n) < sizeof f->message)
      std::vsnprintf(f->message + n, sizeof f->message - static_cast<std::size_t>(n), msg, ap);
    f->raised = true;
  }
  if (jump) std::longjmp(*f->jump, 1);
}
void on_error(int num, const char* msg, va_list ap) { record(current_engine_fault<OdeFaults>(), "error", num, msg, ap, true); }
void on_debug(int num, const char* msg, va_list ap) {
  record(current_engine_fault<OdeFaults>(), "internal error", num, msg, ap, true);
}
void on_message(int num, const char* msg, va_list ap) {
  record(current_engine_fault<OdeFaults>(), "message", num, msg, ap, false);  // ODE goes on; the runner stops
}

// One reference to the ODE library (dInitODE2 / dCloseODE count references). Collision
// data is allocated for the constructing thread.
class OdeLibrary {
 public:
  OdeLibrary() {
    const std::lock_guard<std::mutex> lock(ode_global_mutex());
    dSetErrorHandler(&on_error);
    dSetDebugHandler(&on_debug);
    dSetMessageHandler(&on_message);
    if (dInitODE2(0) == 0) throw std::runtime_error("ode: dInitODE2 failed");
    if (dAllocateODEDataForThread(dAllocateMaskAll) == 0 || dCheckConfiguration("ODE_double_precision") == 0) {
      dCloseODE();
      throw std::runtime_error("ode: no thread data, or the ODE library is not the double-precision build");
    }
  }
  ~OdeLibrary() {
    const std::lock_guard<std::mutex> lock(ode_global_mutex());
    dCloseODE();
  }
  OdeLibrary(const OdeLibrary&) = delete;
  OdeLibrary& operator=(const OdeLibrary&) = delete;
};

class OdeEngine final : public RigidEngine {
 public:
  explicit OdeEngine(ModelPtr model) : RigidEngine("ode", std::move(model), ode::kOptions) {
    const std::lock_guard<std::mutex> lock(ode_global_mutex());
    // A guarded call jumps over the frames between it and ODE's report: no object with a
    // destructor may live in them.
    bool built = false;
    try {
      built = guarded([&] { scene_.build(this->model(), options(), mu()); }) && guarded([&] { scene_.prime(); });
    } catch (...) {
      teardown();
      throw;
    }
    if (!built) {
      teardown();
      throw std::runtime_error(std::string("ode: cannot build the scene: ") + fault_.message);
    }
  }
  ~OdeEngine() override {
    const std::lock_guard<std::mutex> lock(ode_global_mutex());
    teardown();
  }

 private:
  template <class Call>
  bool guarded(Call&& call) {
    return guarded_call<OdeFaults>(fault_, std::forward<Call>(call));
  }
  // Each destruction guarded: after an ODE error its objects may be inconsistent; should
  // ODE complain while they are destroyed, the rest is left rather than the process
  // aborted. The caller holds the lock.
  void teardown() {
    EngineFault ignored;  // the run is over; reports here change nothing
    scene_.destroy([&](auto&& call) { guarded_call<OdeFaults>(ignored, call); });
  }

  HopperState read_state() const override { return scene_.state(); }

  bool advance(const InternalForces& f) override {
    if (scene_.quickstep) {
      // QuickStep swaps ODE's global seed: the lock is taken outside the guarded call, so
      // that a jump out of ODE cannot leave it held.
      const std::lock_guard<std::mutex> lock(ode_global_mutex());
      guarded([&] { scene_.step(f, &quickstep_seed_); });
    } else {
      guarded([&] { scene_.step(f, &quickstep_seed_); });
    }
    if (fault_.broken) return false;
    set_contact(scene_.foot_normal_N(), scene_.touching[ode::kBody]);
    return true;
  }

  // The full 3-D state of both bodies and this engine's QuickStep seed. Nothing else
  // carries over between ODE steps here: contact joints are rebuilt every step,
  // dWorldStep (Dantzig LCP) starts each solve from zero, QuickStep has no warm start in
  // ODE 0.16 but reorders its rows at random, and the force accumulators are empty between
  // steps. A restored run repeats bit for bit.
  void save_state(SnapshotWriter& w) const override {
    for (int i = 0; i < 2; ++i) scene_.save_body(i, w.grow(ode::kBodyStateSize));
    w.put(static_cast<double>(quickstep_seed_));
  }
  void restore_state(SnapshotReader& r) override {
    for (int i = 0; i < 2; ++i) scene_.restore_body(i, r.take(ode::kBodyStateSize));
    quickstep_seed_ = static_cast<unsigned long>(r.next());
  }

  // dContact::surface.mu of the contact template the near callback copies for every
  // contact of the next step (the only place the coefficient lives).
  void set_mu(double mu) override { scene_.set_mu(mu); }

  std::vector<EngineSetting> facts() const override {
    const double e = model().ground().restitution;
    return {
        {"ode.stepper", scene_.quickstep ? "dWorldQuickStep" : "dWorldStep",
         scene_.quickstep ? "projected Gauss-Seidel (SOR 1.3), ode.iterations sweeps, rows reordered at random (own seed, from 0)"
                          : "Dantzig LCP, exact per step"},
        {"ode.mu", format_double(base_mu()), scene_.three_d ? "Coulomb coefficient of both friction rows (mu, mu2)"
                                                            : "Coulomb coefficient of the one friction row"},
        {"ode.contact_mode",
         scene_.three_d ? "dContactApprox1|dContactMu2(mu2=mu)|dContactFDir1(fall line, uphill)|SoftERP|SoftCFM"
                        : "dContactApprox1|dContactMu2(mu2=0)|dContactFDir1(slope tangent)|SoftERP|SoftCFM",
         scene_.three_d ? "friction pyramid: a row along the fall line and one across it, each bounded by mu*N"
                        : "friction bound mu*N; one friction row in the motion plane"},
        {"ode.restitution", format_double(e), e > 0.0 ? "dContactBounce, bounce_vel 0" : "no bounce"},
        {"ode.geometry", "body and foot dSphere, slope dPlane (static), simple space", "spheres do not collide with each other"},
        {"ode.constraint",
         scene_.three_d ? "dJointAMotor per body (dAMotorUser, world X, Y, Z, vel 0, fmax inf); no Plane2D"
                        : "dJointPlane2D per body, angle motor vel 0 fmax inf",
         "hopslope (x,y,z) = ODE (X,-Z,Y), gravity -Y; no rotation"},
        {"ode.integrator", "semi-implicit Euler (ODE): v += a dt, x += v_new dt", "differs from paper eq. (1)"},
        {"ode.stance", "contact feedback normal force on the foot > 0", ""},
        {"ode.version", dGetConfiguration(), "dGetConfiguration()"},
    };
  }

  OdeLibrary library_;  // before the scene: ODE is initialised before and closed after it
  ode::Scene scene_;
  unsigned long quickstep_seed_ = 0;  // ODE's generator is 32-bit: exact in a double
};

}  // namespace

EngineCapabilities ode_engine_capabilities() {
  // Restitution: dContactBounce with bounce_vel 0.
  return {Integrator::semi_implicit_euler, FrictionModel::single_coulomb, true, "", true};
}

std::span<const OptionSpec> ode_engine_options() { return ode::kOptions; }

std::unique_ptr<Engine> make_ode_engine(ModelPtr model) { return std::make_unique<OdeEngine>(std::move(model)); }

}  // namespace hopslope
