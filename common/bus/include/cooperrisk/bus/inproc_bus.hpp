#pragma once
// The in-process bus: every node of a run in one process, no threads needed.
//
// publish() copies the message into the history of every matched subscription;
// spin_once() delivers what is pending, in global publish order, so a run stepped
// by hand with a SimClock is deterministic. It implements the QoS semantics the
// DDS buses get from DDS: KEEP_LAST n per key, TRANSIENT_LOCAL for late joiners,
// request/offer matching of reliability, durability and deadline, deadlines and
// lifespans measured on the injected clock. Liveliness is always "alive".

#include <memory>

#include "cooperrisk/bus/bus.hpp"
#include "cooperrisk/core/clock.hpp"

namespace cooperrisk::bus {

class InProcessBus final : public Bus {
 public:
  /// `clock` times deadlines, lifespans and source stamps; must outlive the bus.
  explicit InProcessBus(const Clock& clock);
  /// Uses the system clock.
  InProcessBus();
  ~InProcessBus() override;

  std::size_t spin_once(std::chrono::nanoseconds timeout) override;
  [[nodiscard]] std::string_view kind() const override { return "inproc"; }

  /// Delivers until nothing is pending (callbacks' publications included), at most
  /// `max_rounds` spin_once(0) rounds. Returns the samples handled.
  std::size_t spin_until_idle(std::size_t max_rounds = 1000);

  /// Samples published and not yet delivered, over all subscriptions.
  [[nodiscard]] std::size_t pending() const;

  struct State;  // shared with the writer and reader handles

 protected:
  std::unique_ptr<detail::ErasedWriter> make_writer(const detail::TopicSpec& spec) override;
  std::unique_ptr<detail::ErasedReader> make_reader(const detail::TopicSpec& spec,
                                                    detail::ErasedCallback callback) override;

 private:
  std::unique_ptr<SystemClock> own_clock_;
  std::shared_ptr<State> state_;
};

}  // namespace cooperrisk::bus
