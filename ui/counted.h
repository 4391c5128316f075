#pragma once
// "1 snapshot", "3 snapshots": a count with its noun in the right number (English; the window has
// no translations yet, so Qt's %n plural forms would print "snapshot(s)").
#include <QString>

namespace heft::ui {

inline QString counted(long long n, const QString& one, const QString& many) {
    return QString::number(n) + ' ' + (n == 1 ? one : many);
}

}  // namespace heft::ui
