//! MATLAB's mapminmax: each input row (and the target) mapped linearly to [-1, 1].

/// A fitted mapminmax for one variable.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MapMinMax {
    min: f64,
    max: f64,
}

impl MapMinMax {
    /// Fits to the range of `values` (non-empty).
    pub fn fit(values: impl Iterator<Item = f64>) -> MapMinMax {
        let (mut min, mut max) = (f64::INFINITY, f64::NEG_INFINITY);
        for v in values {
            min = min.min(v);
            max = max.max(v);
        }
        MapMinMax { min, max }
    }

    /// Maps to [-1, 1]. A constant variable (zero range) maps to 0 rather than dividing by
    /// zero; its inverse maps everything back to the constant.
    pub fn apply(&self, x: f64) -> f64 {
        let range = self.max - self.min;
        if range > 0.0 {
            2.0 * (x - self.min) / range - 1.0
        } else {
            0.0
        }
    }

    /// The inverse map.
    pub fn reverse(&self, y: f64) -> f64 {
        let range = self.max - self.min;
        if range > 0.0 {
            (y + 1.0) * range / 2.0 + self.min
        } else {
            self.min
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn maps_the_range_to_minus_one_one_and_back() {
        let m = MapMinMax::fit([2.0, 4.0, 3.0].into_iter());
        assert_eq!(m.apply(2.0), -1.0);
        assert_eq!(m.apply(4.0), 1.0);
        assert_eq!(m.reverse(m.apply(3.3)), 3.3);
    }

    #[test]
    fn constant_series_does_not_divide_by_zero() {
        let m = MapMinMax::fit([5.0, 5.0].into_iter());
        assert_eq!(m.apply(5.0), 0.0);
        assert_eq!(m.reverse(0.7), 5.0);
    }
}
