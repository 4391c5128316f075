#pragma once
// A form whose long rows put the field under its label, so that a dock stays narrow enough for
// a 1024-pixel screen (the label and the field side by side only where both fit).
#include <QFormLayout>

namespace heft::ui {

inline QFormLayout* compactForm(QWidget* parent = nullptr) {
    auto* form = new QFormLayout(parent);
    form->setRowWrapPolicy(QFormLayout::WrapLongRows);
    return form;
}

}  // namespace heft::ui
