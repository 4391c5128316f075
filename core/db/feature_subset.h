#pragma once
// An object feature set without some of its objects: what recognition would see had they never
// been taught (recognize-eval --holdout scores the refusal of unknown products with it).
#include "core/db/object_database.h"

#include <set>
#include <string>

namespace heft::db {

// Every row, snapshot map and name of the objects in `leaveOut` removed; the others keep their
// order (object indices renumbered). Names not in the set are ignored.
ObjectFeatureSet withoutObjects(const ObjectFeatureSet& set, const std::set<std::string>& leaveOut);

}  // namespace heft::db
