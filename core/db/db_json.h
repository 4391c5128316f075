#pragma once
// The object database as one JSON document (`heft db export` / `heft db import`): everything a
// database holds, readable by other tools. Descriptors are arrays of their 128 values; images
// and label masks are base64 PNG.
#include "core/db/records.h"

#include <string>

namespace heft::db {

constexpr int kJsonFormat = 1;

void writeJson(const DatabaseContents& contents, const std::string& path);  // throws heft::Error
// Throws heft::Error naming the file and the first thing wrong with it.
DatabaseContents readJson(const std::string& path);

}  // namespace heft::db
