//! What an estimate's error is relative to (the summary's `theta_error_relative_final` and the
//! rod friction estimates' errors).

/// What the error of parameter `j` is relative to: `|theta_j|` (kg or N m), or, where the truth
/// is 0 and a relative error means nothing, the parameter's scale `D_j` (the estimator's
/// `scale`, as the rate limit (12) normalises by it).
pub fn error_divisor(theta_true: f64, scale: f64) -> f64 {
    if theta_true == 0.0 {
        scale
    } else {
        theta_true.abs()
    }
}
