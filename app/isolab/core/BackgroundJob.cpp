#include "BackgroundJob.h"

#include <QMetaObject>
#include <QPointer>

#include <algorithm>
#include <cmath>
#include <exception>

namespace isolab::app {

bool JobContext::progress(double fraction, const char* stage) {
    if (std::isfinite(fraction)) {
        const int permille = static_cast<int>(std::lround(std::clamp(fraction, 0.0, 1.0) * 1000));
        const QString stageText = stage ? QString::fromUtf8(stage) : QString();
        // Throttle: only changes are posted to the GUI thread.
        if (permille != m_lastPermille || stageText != m_lastStage) {
            m_lastPermille = permille;
            m_lastStage = stageText;
            if (m_report) m_report(permille, stageText);
        }
    }
    return !cancelled();
}

BackgroundJob::BackgroundJob(QObject* parent) : QObject(parent) {}

BackgroundJob::~BackgroundJob() {
    for (auto& run : m_runs) run.cancel->store(true);
    for (auto& run : m_runs)
        if (run.thread.joinable()) run.thread.join();
}

void BackgroundJob::reapFinished() {
    for (auto it = m_runs.begin(); it != m_runs.end();) {
        if (it->done->load()) {
            if (it->thread.joinable()) it->thread.join();
            it = m_runs.erase(it);
        } else {
            ++it;
        }
    }
}

void BackgroundJob::cancel() {
    for (auto& run : m_runs) run.cancel->store(true);
    ++m_generation;
    if (m_running) {
        m_running = false;
        emit finished();
    }
}

void BackgroundJob::start(const QString& name, Work work) {
    for (auto& run : m_runs) run.cancel->store(true);
    reapFinished();

    const quint64 generation = ++m_generation;
    m_running = true;
    m_name = name;
    emit started(name);

    Run run;
    run.cancel = std::make_shared<std::atomic<bool>>(false);
    run.done = std::make_shared<std::atomic<bool>>(false);

    // Posting to `this` from the worker is safe: a queued functor whose context object is gone is
    // never run, and the destructor joins the threads before the object goes.
    auto report = [this, generation, name](int permille, QString stage) {
        QMetaObject::invokeMethod(
            this,
            [this, generation, permille, stage = stage.isEmpty() ? name : stage] {
                if (generation == m_generation) emit progressChanged(permille, stage);
            },
            Qt::QueuedConnection);
    };

    run.thread = std::thread([this, generation, work = std::move(work), cancel = run.cancel, done = run.done,
                              report = std::move(report)]() mutable {
        JobContext context(cancel, std::move(report));
        Finish finish;
        QString error;
        try {
            finish = work(context);
        } catch (const std::exception& e) {
            error = QString::fromUtf8(e.what());
            if (error.isEmpty()) error = QStringLiteral("unknown error");
        } catch (...) {
            error = QStringLiteral("unknown error");
        }
        const bool wasCancelled = cancel->load();
        QMetaObject::invokeMethod(
            this,
            [this, generation, wasCancelled, finish = std::move(finish), error] {
                if (generation != m_generation || wasCancelled) return;
                m_running = false;
                // finished() first: a Finish may open a modal dialog or start the next job.
                emit finished();
                if (!error.isEmpty()) emit failed(error);
                else if (finish) finish();
            },
            Qt::QueuedConnection);
        done->store(true);
    });
    m_runs.push_back(std::move(run));
}

}  // namespace isolab::app
