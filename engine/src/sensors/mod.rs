//! Sensors: what the controller is allowed to read, at the rate a real sensor delivers it.
//!
//! S3 samples both F/T sensors (the human's handle, the robot's wrist) at 125 Hz; between
//! samples the last reading is held. The wrist reading is the grasp coupling's wrench
//! ([`crate::coupling`]); the handle reading is the human's applied wrench.

/// A sample-and-hold sensor of a 6-vector (force, torque).
#[derive(Clone, Debug)]
pub struct SampleHold {
    period: u64,
    value: [f64; 6],
}

impl SampleHold {
    /// A sensor sampling every `period` ticks (≥ 1).
    pub fn new(period: u64) -> SampleHold {
        SampleHold {
            period: period.max(1),
            value: [0.0; 6],
        }
    }

    /// The sensor's period in ticks for a sample rate and a control rate.
    pub fn period_for(sensor_hz: f64, control_hz: f64) -> u64 {
        ((control_hz / sensor_hz).round() as u64).max(1)
    }

    /// Offers the true value at tick `k`; returns the reading (held between samples).
    pub fn read(&mut self, k: u64, truth: [f64; 6]) -> [f64; 6] {
        if k.is_multiple_of(self.period) {
            self.value = truth;
        }
        self.value
    }
}
