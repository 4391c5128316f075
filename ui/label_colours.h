#pragma once
// One colour per feature label, the same in every view: arm, object, background (rejected), unknown.
#include <QColor>

namespace heft::ui {

inline QColor labelColour(int label) {
    switch (label) {
    case 0: return {255, 150, 40};   // arm
    case 1: return {60, 220, 90};    // object
    case 2: return {110, 140, 255};  // background: rejected by the motion filter or the workspace
    default: return {210, 210, 210}; // not snapshotted yet
    }
}

}  // namespace heft::ui
