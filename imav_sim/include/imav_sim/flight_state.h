// The on-board controller's states: the subset of the AR.Drone's navdata states it goes through.
#pragma once

namespace imav::sim {

enum class FlightState { kLanded, kTakingOff, kHovering, kFlying, kLanding, kCrashed };

inline const char* FlightStateName(FlightState s) {
  switch (s) {
    case FlightState::kLanded: return "LANDED";
    case FlightState::kTakingOff: return "TAKING_OFF";
    case FlightState::kHovering: return "HOVERING";
    case FlightState::kFlying: return "FLYING";
    case FlightState::kLanding: return "LANDING";
    case FlightState::kCrashed: return "CRASHED";
  }
  return "?";
}

inline bool IsAirborne(FlightState s) {
  return s == FlightState::kTakingOff || s == FlightState::kHovering || s == FlightState::kFlying ||
         s == FlightState::kLanding;
}

}  // namespace imav::sim
