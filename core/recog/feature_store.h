#pragma once
// The recognizer's prepared features as one file beside the database (DB.features, issue 44):
// what it searches and checks, as indexed (after recog.object_frame), with the learned layouts,
// so that opening a library is mapping a file, not reading every feature row of the database and
// decoding every learned picture. The file is mapped read-only (core/io/mapped_file.h): its pages
// are shared by every process that opens it and read only when touched; descriptors stay as
// SIFT's own bytes there.
//
// A store is used only for the database state and preparation it was written for: its key (the
// database's identity, ObjectDatabase::identity, and the parameters that shape the preparation)
// must equal the caller's. Every section carries a checksum. Checked on every open: the header,
// every count and index against it, the objects of the rows (they index arrays), the negatives
// and the layouts; a stale, truncated, altered or foreign file is refused (rebuilt by the
// caller), never used and never a crash. The per-row values (descriptors, views, positions,
// sizes: the bulk) are not read on open, only where a search touches them, and the set's columns
// view the mapping (core/io/column.h): a changed byte there changes a distance or a position,
// not a control path, and `heft db check` verifies them whole. Writes go to a temporary renamed
// into place, so a process that has the old store mapped keeps reading the old, whole file.
#include "core/db/object_database.h"
#include "core/recog/layout.h"

#include <memory>
#include <string>
#include <vector>

namespace heft {

class MappedFile;

// What the recognizer keeps of a database once prepared.
struct PreparedFeatures {
    // The store this was read from, if any: set's descriptors and negatives point into it, so it
    // travels with them (whoever moves the set out keeps this alive as long).
    std::shared_ptr<const MappedFile> mapping;
    db::ObjectFeatureSet set;   // descriptors and negatives kept as given (CV_8U or CV_32F); no pictures
    Column<float> sizes_m;      // per row: physical size, 0 unknown
    LearnedLayouts layouts;
};

// Beside the database (DB.features), or for a server in the user's cache folder (index_file.h).
std::string featureStorePath(const std::string& databasePath);

// Writes `prepared` under `key` (any text: compared whole on open). False, and nothing left
// behind, when the folder cannot be written.
bool writeFeatureStore(const std::string& path, const std::string& key, const db::ObjectFeatureSet& set,
                       const Column<float>& sizes_m, const LearnedLayouts& layouts);

// True when the store at `path` was written under `key` and is intact: `out` filled (its
// descriptors and negatives pointing into out.mapping). False otherwise, `out` untouched, with
// why in `problem` ("absent", "stale", or what is wrong).
bool openFeatureStore(const std::string& path, const std::string& key, PreparedFeatures& out,
                      std::string* problem = nullptr);

// "" when every byte of the store at `path` (descriptors included) is what it was written as.
std::string featureStoreProblem(const std::string& path);

}  // namespace heft
