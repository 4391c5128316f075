#pragma once
// Train the arm, then teach a list of objects, each in one or more grasps: the sequence every
// experiment runs (Tables 1-3, Figure 8, aspects, the live experiment's in-process sessions), in
// one place. Each session is a hw::TeachingSession; in memory, or stored into a database as
// `heft train-arm` and `heft teach [--resume]` store them.
#include "hw/session/teaching_session.h"

#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace heft::db { class ObjectDatabase; }

namespace heft::hw {

// One object of the batch: the rig that holds it and the grasps it is taught in, in turn (each a
// session; the later ones are resumed into the first when stored). No grasps: one session with
// the rig's own grasp.
struct BatchObject {
    std::string name;
    sim::SimParams sim;
    std::vector<sim::GraspAngles> grasps;
};

struct BatchTeaching {
    int maxSnapshots = 0;      // per session (0: the whole motion)
    bool nativeRate = false;   // TeachingRequest::nativeRate
    bool scoreWithTruth = false;
    std::shared_ptr<const sim::TextureSet> textures;
    std::string armLabel;      // the arm training's progress label
    // Each object session's progress label (object k of the list, grasp g of its grasps).
    std::function<std::string(size_t object, size_t grasp)> label;
    db::ObjectDatabase* database = nullptr;  // stored as the CLI stores them (nullptr: in memory)
};

struct BatchHooks {
    // How each session runs (the command line's progress and Ctrl-C): default TeachingSession::run
    // or runInto(database).
    std::function<SessionOutcome(TeachingSession&)> run;
    std::function<void(int session)> before;  // before each session: 0 the arm's, then 1, 2, ...
};

struct TaughtBatch {
    SessionOutcome arm;
    ArmFeatures armFeatures;
    std::shared_ptr<const ArmDatabase> armDatabase;
    std::vector<std::vector<SessionOutcome>> objects;  // per object, per grasp
};

TaughtBatch teachAll(const Settings& settings, const BatchTeaching& batch, const std::vector<BatchObject>& objects,
                     const BatchHooks& hooks = {});

}  // namespace heft::hw
