#pragma once
// Editors for the settings tree made from each parameter's type and limits (core/params.h): a
// combo box for choices and booleans, at least as wide as its longest choice; a text field for
// numbers, with the allowed range as its hint. A number is never clamped or rounded by its
// editor (a spin box turned -100 into 100 without a word): the registry has the only word when
// the value is committed, and the settings panel shows its refusal and keeps the old value.
#include <QStyledItemDelegate>

namespace heft { class ParamSet; }

namespace heft::ui {

class ParamDelegate : public QStyledItemDelegate {
    Q_OBJECT
public:
    ParamDelegate(const ParamSet& registry, QObject* parent = nullptr);
    QWidget* createEditor(QWidget* parent, const QStyleOptionViewItem& option, const QModelIndex& index) const override;
    void setEditorData(QWidget* editor, const QModelIndex& index) const override;
    void setModelData(QWidget* editor, QAbstractItemModel* model, const QModelIndex& index) const override;
    void updateEditorGeometry(QWidget* editor, const QStyleOptionViewItem& option, const QModelIndex& index) const override;

private:
    const ParamSet& registry_;
};

}  // namespace heft::ui
