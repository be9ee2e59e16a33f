#pragma once
/// @file BackgroundJob.h
/// @brief Runs long work (loading, isosurface extraction) on a worker thread so the GUI never
/// freezes. The work returns a closure that is run on the GUI thread when it is done; starting a new
/// run cancels the previous one and drops its closure.

#include <QObject>
#include <QString>

#include <atomic>
#include <functional>
#include <memory>
#include <thread>
#include <vector>

namespace isolab::app {

/// What a running job sees: its cancel flag and a progress sink.
class JobContext {
public:
    bool cancelled() const { return m_cancel->load(std::memory_order_relaxed); }
    /// Reports progress in [0, 1] (stage may be null); returns false once the job is cancelled,
    /// so it can be handed straight to the libraries' progress callbacks.
    bool progress(double fraction, const char* stage = nullptr);

private:
    friend class BackgroundJob;
    JobContext(std::shared_ptr<std::atomic<bool>> cancel, std::function<void(int, QString)> report)
        : m_cancel(std::move(cancel)), m_report(std::move(report)) {}
    std::shared_ptr<std::atomic<bool>> m_cancel;
    std::function<void(int, QString)> m_report;
    int m_lastPermille = -1;
    QString m_lastStage;
};

class BackgroundJob : public QObject {
    Q_OBJECT
public:
    /// Runs on the GUI thread after the work, unless the run was cancelled or superseded.
    using Finish = std::function<void()>;
    /// Runs on the worker thread.
    using Work = std::function<Finish(JobContext&)>;

    explicit BackgroundJob(QObject* parent = nullptr);
    /// Cancels every run and waits for the threads.
    ~BackgroundJob() override;

    /// Starts work on a new thread; the previous run, if any, is cancelled and its Finish dropped.
    void start(const QString& name, Work work);
    /// Cancels the current run (its Finish is dropped).
    void cancel();
    bool isRunning() const { return m_running; }
    const QString& name() const { return m_name; }

signals:
    void started(const QString& name);
    /// permille in [0, 1000]; stage is the library's stage name or the job name.
    void progressChanged(int permille, const QString& stage);
    /// A run is over (not emitted for a superseded run); comes just before its Finish or failed().
    void finished();
    /// The work threw; message is the exception's what().
    void failed(const QString& message);

private:
    struct Run {
        std::shared_ptr<std::atomic<bool>> cancel;
        std::shared_ptr<std::atomic<bool>> done;
        std::thread thread;
    };
    void reapFinished();

    std::vector<Run> m_runs;
    quint64 m_generation = 0;
    bool m_running = false;
    QString m_name;
};

}  // namespace isolab::app
