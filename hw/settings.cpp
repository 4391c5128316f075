#include "hw/settings.h"

namespace heft::hw {

void Settings::bindAll() {
    registry_ = ParamSet();
    sift.bind(registry_);
    stereo.bind(registry_);
    tracker.bind(registry_);
    snapshot.bind(registry_);
    arm.bind(registry_);
    motion.bind(registry_);
    region.bind(registry_);
    refine.bind(registry_);
    recog.bind(registry_);
    learn.bind(registry_);
    extract.bind(registry_);
    rgbd.bind(registry_);
    sim.bind(registry_);
    driver.bind(registry_);
    rgbdSim.bind(registry_);
    // Old names still read from stored sessions, settings files and scripts.
    registry_.addRename("recog.refine_px", "recog.model_px");  // the homography's fitting error
}

}  // namespace heft::hw
