#pragma once
// What a session of the object database was: the two teaching sessions of paper 1 (which the
// teaching engine runs), a model learned from one image, a manual segmentation, a test image.
#include <string>

namespace heft {

enum class SessionKind { ArmTraining, ObjectTeaching, Image, Manual, Test };
// The stored name: arm_training, object_teaching, image, manual, test.
const char* sessionKindName(SessionKind k);
SessionKind sessionKindFromName(const std::string& name);  // throws heft::Error naming it

}  // namespace heft
