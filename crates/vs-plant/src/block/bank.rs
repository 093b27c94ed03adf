//! Banks of scalar elements, `K` channels stepped together: the actuator `u = f_u(v)` and
//! the sensor `y_m = f_y(y)` of a sampled loop, one element per channel (paper B's square
//! plant with m actuator and m sensor hysteresis blocks), and chains of elements on one
//! channel (a saturation followed by a backlash).
//!
//! What is a bank:
//!
//! - [`Passthrough`], the identity on any number of channels;
//! - any single [`ScalarElement`], as a one-channel bank (no `[e]` wrapping);
//! - an array `[E; K]` of one element type;
//! - a tuple `(E1, E2)`, `(E1, E2, E3)` or `(E1, E2, E3, E4)` of possibly different element
//!   types, for 2 to 4 channels.
//!
//! These impls live here, beside [`ScalarElement`], because coherence requires it: the
//! blanket impl for every element and the impls for arrays and tuples can coexist only in
//! the crate that owns `ScalarElement`, which alone knows that no array or tuple is an
//! element.
//!
//! A bank is stepped once per integration step with the current input, so an element with
//! memory (backlash, hysteresis) sees the signal at the integration rate, not only at the
//! controller's samples.

use nalgebra::SVector;

use super::ScalarElement;

/// `K` scalar channels stepped together.
///
/// Every [`ScalarElement`] is an `ElementBank<1>`, so with both traits in scope a call
/// `element.step(v)` is ambiguous: write `ScalarElement::step(&mut element, v)` (or import
/// only the trait you call).
pub trait ElementBank<const K: usize> {
    /// Steps every channel with its input and returns the outputs.
    fn step(&mut self, input: &SVector<f64, K>) -> SVector<f64, K>;
    /// Returns every channel to its initial state.
    fn reset(&mut self);
}

/// The identity: no actuator or sensor element (an ideal actuator and sensor).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Passthrough;

impl<const K: usize> ElementBank<K> for Passthrough {
    #[inline]
    fn step(&mut self, input: &SVector<f64, K>) -> SVector<f64, K> {
        *input
    }
    fn reset(&mut self) {}
}

/// One element is a one-channel bank.
impl<E: ScalarElement> ElementBank<1> for E {
    #[inline]
    fn step(&mut self, input: &SVector<f64, 1>) -> SVector<f64, 1> {
        SVector::<f64, 1>::new(ScalarElement::step(self, input.x))
    }
    fn reset(&mut self) {
        ScalarElement::reset(self);
    }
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

/// Tuple banks: channel i goes through the tuple's i-th element.
macro_rules! tuple_bank {
    ($k:literal; $($element:ident $value:ident $index:tt),+) => {
        impl<$($element: ScalarElement),+> ElementBank<$k> for ($($element,)+) {
            #[inline]
            fn step(&mut self, input: &SVector<f64, $k>) -> SVector<f64, $k> {
                // The input has exactly as many channels as the tuple has elements.
                let [[$($value),+]] = input.data.0;
                SVector::<f64, $k>::new($(self.$index.step($value)),+)
            }
            fn reset(&mut self) {
                $(self.$index.reset();)+
            }
        }
    };
}

tuple_bank!(2; E1 v1 0, E2 v2 1);
tuple_bank!(3; E1 v1 0, E2 v2 1, E3 v3 2);
tuple_bank!(4; E1 v1 0, E2 v2 1, E3 v3 2, E4 v4 3);

/// Two elements in series on one channel: `first` then `second`, that is
/// `u = second(first(v))` (a saturation followed by a backlash). Built by
/// [`ScalarElement::then`] or directly.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Chain<A, B> {
    /// The element the input enters.
    pub first: A,
    /// The element whose output is the chain's.
    pub second: B,
}

impl<A: ScalarElement, B: ScalarElement> Chain<A, B> {
    /// `first` then `second`.
    pub fn new(first: A, second: B) -> Self {
        Self { first, second }
    }
}

impl<A: ScalarElement, B: ScalarElement> ScalarElement for Chain<A, B> {
    #[inline]
    fn step(&mut self, v: f64) -> f64 {
        let inner = self.first.step(v);
        self.second.step(inner)
    }
    fn current_output(&self) -> f64 {
        self.second.current_output()
    }
    fn reset(&mut self) {
        self.first.reset();
        self.second.reset();
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    // With both traits in scope an element has two `step` methods (`ScalarElement::step`
    // on f64, `ElementBank::<1>::step` on a vector), so calls name their trait.

    /// A unit-slope play operator of half-width w (backlash), written here for the test.
    #[derive(Debug, Clone, Copy)]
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

    /// `2 v`, memoryless.
    #[derive(Debug, Clone, Copy)]
    struct Double(f64);

    impl ScalarElement for Double {
        fn step(&mut self, v: f64) -> f64 {
            self.0 = 2.0 * v;
            self.0
        }
        fn current_output(&self) -> f64 {
            self.0
        }
        fn reset(&mut self) {
            self.0 = 0.0;
        }
    }

    fn play(half_width: f64) -> Play {
        Play {
            half_width,
            output: 0.0,
        }
    }

    #[test]
    fn banks_step_each_channel_and_reset() {
        let mut bank = [play(0.5), play(1.0)];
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

    #[test]
    fn single_elements_tuples_and_chains_equal_their_parts_stepped_by_hand() {
        let inputs = [0.3, 2.0, 1.7, -0.4, -2.5, 0.9];
        // One element as a one-channel bank against the element itself.
        let (mut bank, mut alone) = (play(0.5), play(0.5));
        // A tuple of two element types against each element stepped alone.
        let (mut pair, mut left, mut right) = ((play(0.25), Double(0.0)), play(0.25), Double(0.0));
        // A chain against composition by hand.
        let (mut chain, mut inner, mut outer) =
            (Double(0.0).then(play(1.0)), Double(0.0), play(1.0));
        for &v in &inputs {
            let y = ElementBank::<1>::step(&mut bank, &SVector::<f64, 1>::new(v));
            assert_eq!(y.x, ScalarElement::step(&mut alone, v));
            let y = ElementBank::<2>::step(&mut pair, &SVector::<f64, 2>::new(v, -v));
            assert_eq!(
                (y.x, y.y),
                (
                    ScalarElement::step(&mut left, v),
                    ScalarElement::step(&mut right, -v)
                )
            );
            let by_hand = ScalarElement::step(&mut outer, ScalarElement::step(&mut inner, v));
            assert_eq!(ScalarElement::step(&mut chain, v), by_hand);
            assert_eq!(chain.current_output(), outer.current_output());
        }
        let mut four = (play(0.1), Double(0.0), play(0.2), Double(0.0));
        let y = ElementBank::<4>::step(&mut four, &SVector::<f64, 4>::new(1.0, 2.0, 3.0, 4.0));
        assert_eq!(y, SVector::<f64, 4>::new(0.9, 4.0, 2.8, 8.0));
        ElementBank::<4>::reset(&mut four);
        assert_eq!((four.0.output, four.3.0), (0.0, 0.0));
        ScalarElement::reset(&mut chain);
        assert_eq!(chain.current_output(), 0.0);
        assert_eq!(chain.first.current_output(), 0.0);
    }
}
