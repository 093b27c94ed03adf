//! Banks of scalar nonlinear elements between controller and plant (actuator `u = f_u(v)`)
//! and between plant and controller (sensor `y_m = f_y(y)`), one element per channel, as in
//! paper B's square plant with m actuator and m sensor hysteresis blocks.
//!
//! A bank is stepped once per integration step with the current input, so an element with
//! memory (backlash, hysteresis) sees the signal at the integration rate, not only at the
//! controller's samples.

use nalgebra::SVector;
use vs_plant::block::ScalarElement;

/// `K` scalar channels stepped together.
pub trait ElementBank<const K: usize> {
    /// Steps every channel with its input and returns the outputs.
    fn step(&mut self, input: &SVector<f64, K>) -> SVector<f64, K>;
    /// Returns every channel to its initial state.
    fn reset(&mut self);
}

/// The identity: no actuator or sensor element (paper A's ideal actuator and sensor).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Passthrough;

impl<const K: usize> ElementBank<K> for Passthrough {
    #[inline]
    fn step(&mut self, input: &SVector<f64, K>) -> SVector<f64, K> {
        *input
    }
    fn reset(&mut self) {}
}

impl<E: ScalarElement, const K: usize> ElementBank<K> for [E; K] {
    #[inline]
    fn step(&mut self, input: &SVector<f64, K>) -> SVector<f64, K> {
        let mut output = *input;
        for (channel, element) in output.iter_mut().zip(self.iter_mut()) {
            *channel = element.step(*channel);
        }
        output
    }
    fn reset(&mut self) {
        for element in self.iter_mut() {
            element.reset();
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A unit-slope play operator of half-width w (backlash), written here for the test.
    struct Play {
        half_width: f64,
        output: f64,
    }

    impl ScalarElement for Play {
        fn step(&mut self, v: f64) -> f64 {
            self.output = self.output.clamp(v - self.half_width, v + self.half_width);
            self.output
        }
        fn current_output(&self) -> f64 {
            self.output
        }
        fn reset(&mut self) {
            self.output = 0.0;
        }
    }

    #[test]
    fn banks_step_each_channel_and_reset() {
        let mut bank = [
            Play {
                half_width: 0.5,
                output: 0.0,
            },
            Play {
                half_width: 1.0,
                output: 0.0,
            },
        ];
        let y = ElementBank::<2>::step(&mut bank, &SVector::<f64, 2>::new(2.0, 2.0));
        assert_eq!(y, SVector::<f64, 2>::new(1.5, 1.0));
        // Reversal inside the dead band leaves the outputs where they are.
        let y = ElementBank::<2>::step(&mut bank, &SVector::<f64, 2>::new(1.8, 1.5));
        assert_eq!(y, SVector::<f64, 2>::new(1.5, 1.0));
        ElementBank::<2>::reset(&mut bank);
        assert_eq!(bank[0].current_output(), 0.0);
        let mut id = Passthrough;
        assert_eq!(
            ElementBank::<2>::step(&mut id, &SVector::<f64, 2>::new(3.0, -1.0)),
            SVector::<f64, 2>::new(3.0, -1.0)
        );
    }
}
