#pragma once
// The paper's baseline: a database made by segmenting teaching snapshots by hand. Snapshots of a
// taught object become test images (their stored left image; source "snapshot ID"); once an
// operator has labelled them, each one's stored features take the class under them (the object's
// class: object; arm: arm; anything else: background) and go into a manual database, one manual
// session per object.
#include "core/db/object_database.h"

#include <string>
#include <vector>

namespace heft {

// `count` snapshots of `object` spread evenly over its taught session, those that kept an image.
// Throws heft::Error when the object is not taught or kept no images.
std::vector<db::TestImage> snapshotImagesFor(const db::ObjectDatabase& source, const std::string& object, int count = 6);

// Builds (adds to) `out` from the labelled snapshot images; returns the snapshots written.
// Throws heft::Error, before writing anything, for an image whose snapshot is not in `source`.
int buildManualDatabase(const db::ObjectDatabase& source, const std::vector<db::TestImage>& labelled,
                        db::ObjectDatabase& out);

}  // namespace heft
