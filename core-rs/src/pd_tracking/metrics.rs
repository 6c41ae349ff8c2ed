//! Tracking error per joint group: the angle (degrees) of the rotation between the
//! ragdoll's joint and the mocap's, `|log(q_d·q⁻¹)|`, averaged over the joints of a group
//! and over the recorded steps.

use super::gains::JointGroup;

/// Running sums of the joint-angle error.
#[derive(Clone, Debug, PartialEq)]
pub struct TrackingStats {
    sum: [f64; 9],
    count: [u64; 9],
    max: [f64; 9],
    last_sum: [f64; 9],
    last_count: [u64; 9],
}

impl Default for TrackingStats {
    fn default() -> Self {
        Self::new()
    }
}

impl TrackingStats {
    pub fn new() -> TrackingStats {
        TrackingStats {
            sum: [0.0; 9],
            count: [0; 9],
            max: [0.0; 9],
            last_sum: [0.0; 9],
            last_count: [0; 9],
        }
    }

    /// Starts a new sample (one step): the "last" errors are reset.
    pub fn begin_sample(&mut self) {
        self.last_sum = [0.0; 9];
        self.last_count = [0; 9];
    }

    /// Adds the error of one joint (degrees).
    pub fn add(&mut self, group: JointGroup, error_deg: f64) {
        let g = group.index();
        self.sum[g] += error_deg;
        self.count[g] += 1;
        self.last_sum[g] += error_deg;
        self.last_count[g] += 1;
        if error_deg > self.max[g] || error_deg.is_nan() {
            self.max[g] = error_deg;
        }
    }

    /// Mean error of a group over everything recorded (degrees); `None` when the group has
    /// no joint.
    pub fn mean(&self, group: JointGroup) -> Option<f64> {
        let g = group.index();
        (self.count[g] > 0).then(|| self.sum[g] / self.count[g] as f64)
    }

    /// Largest error of a group (degrees).
    pub fn max(&self, group: JointGroup) -> Option<f64> {
        let g = group.index();
        (self.count[g] > 0).then_some(self.max[g])
    }

    /// Mean error of a group in the last sample (degrees).
    pub fn last(&self, group: JointGroup) -> Option<f64> {
        let g = group.index();
        (self.last_count[g] > 0).then(|| self.last_sum[g] / self.last_count[g] as f64)
    }

    /// Mean over every joint and sample (degrees): the number the tests bound.
    pub fn mean_all(&self) -> f64 {
        let n: u64 = self.count.iter().sum();
        if n == 0 {
            return 0.0;
        }
        self.sum.iter().sum::<f64>() / n as f64
    }

    /// Number of joint samples recorded.
    pub fn samples(&self) -> u64 {
        self.count.iter().sum()
    }
}
