#pragma once
// `heft gui --script FILE --screenshot DIR`: drives the window unattended, one command per line,
// through the same slots the widgets call, and saves screenshots of each main view.
//   database PATH | snapshots N | train-arm | teach NAME | refine | recognize on|off | preview SECONDS
//   expect-recognized NAME SECONDS | review NAME | model NAME | view both|left|right [ZOOM]
//   experiment NAME OBJECTS [ARGS] | aspects-plot RESULT.json | labelling TESTSET | compare A B TESTSET
//   set NAME=VALUE | screenshot NAME | quit
// Lines starting with '#' are comments. A failing session or command ends the run with exit 2.
#include <QObject>
#include <QStringList>

namespace heft::ui {

class MainWindow;

class GuiScript : public QObject {
    Q_OBJECT
public:
    // Throws heft::Error when the file cannot be read.
    GuiScript(MainWindow& window, const QString& path, QString screenshotDir, QObject* parent = nullptr);
    void start();

signals:
    void finished(int exitCode);

private:
    void next();
    void fail(const QString& why);
    void screenshot(const QString& name);
    void expectRecognized(const QString& arg);
    bool selectObject(const QString& name);
    bool setView(const QString& arg);
    void compare(const QString& arg);
    void experiment(const QString& arg);
    void rgbd(const QString& cmd, const QString& arg);
    MainWindow& window_;
    QStringList lines_;
    QString dir_;
    int at_ = 0;
    bool waiting_ = false;
};

}  // namespace heft::ui
