//! Small dense helpers shared by the design-time and construction-time code (never per step).

/// ‖M‖₂ (0 for an empty matrix).
pub fn spectral_norm(m: &nalgebra::DMatrix<f64>) -> f64 {
    if m.is_empty() {
        return 0.0;
    }
    m.clone()
        .svd(false, false)
        .singular_values
        .iter()
        .fold(0.0f64, |a, &b| a.max(b))
}
