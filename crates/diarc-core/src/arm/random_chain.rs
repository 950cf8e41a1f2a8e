//! Random serial chains of `n` revolute joints as URDF text, for the property tests of the arm
//! at every joint count: random link masses (kg), inertias from random box-like mass
//! distributions (so the principal moments obey the triangle inequality), joint origins with
//! random `xyz` (m) and `rpy` (rad), random unit axes, and fixed joints in between (some
//! carrying mass). The payload frame `tip` hangs off the last link by a fixed joint.
//!
//! Test support, not library API: compiled for this crate's tests and, with the cargo feature
//! `testing`, for the workspace's tests and benches.

/// A small deterministic generator (SplitMix64), so one proptest seed gives one chain.
pub struct SplitMix(u64);

impl SplitMix {
    pub fn new(seed: u64) -> Self {
        Self(seed)
    }

    fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }

    /// Uniform in `[lo, hi)`.
    pub fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        let unit = (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64;
        lo + (hi - lo) * unit
    }

    fn chance(&mut self, p: f64) -> bool {
        self.uniform(0.0, 1.0) < p
    }

    fn triple(&mut self, lo: f64, hi: f64) -> [f64; 3] {
        [
            self.uniform(lo, hi),
            self.uniform(lo, hi),
            self.uniform(lo, hi),
        ]
    }
}

fn xyz(v: [f64; 3]) -> String {
    format!("{:.17e} {:.17e} {:.17e}", v[0], v[1], v[2])
}

/// An `<inertial>` of a body of random mass (kg) spread over a random box of half-extents
/// `x, y, z` (m): principal moments `m (y^2 + z^2)`, ... (kg m^2, each at most the sum of the
/// others), turned by a random `rpy` and placed at a random centre of mass.
fn inertial(rng: &mut SplitMix) -> String {
    let mass = rng.uniform(0.5, 20.0);
    let [x, y, z] = rng.triple(0.05, 0.5);
    let (ixx, iyy, izz) = (
        mass * (y * y + z * z) / 3.0,
        mass * (x * x + z * z) / 3.0,
        mass * (x * x + y * y) / 3.0,
    );
    format!(
        r#"<inertial><origin xyz="{}" rpy="{}"/><mass value="{mass:.17e}"/>
           <inertia ixx="{ixx:.17e}" ixy="0" ixz="0" iyy="{iyy:.17e}" iyz="0" izz="{izz:.17e}"/>
           </inertial>"#,
        xyz(rng.triple(-0.4, 0.4)),
        xyz(rng.triple(-3.0, 3.0)),
    )
}

/// A random unit axis.
fn unit_axis(rng: &mut SplitMix) -> [f64; 3] {
    loop {
        let v = rng.triple(-1.0, 1.0);
        let norm = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
        if norm > 0.2 && norm <= 1.0 {
            return v.map(|c| c / norm);
        }
    }
}

fn fixed_joint(rng: &mut SplitMix, name: &str, parent: &str, child: &str) -> String {
    format!(
        r#"<joint name="{name}" type="fixed"><parent link="{parent}"/><child link="{child}"/>
           <origin xyz="{}" rpy="{}"/></joint>"#,
        xyz(rng.triple(-0.5, 0.5)),
        xyz(rng.triple(-3.0, 3.0)),
    )
}

/// A random serial chain of `n` revolute joints `j1..jn` from `base` to the payload frame `tip`.
pub fn random_chain_urdf(n: usize, rng: &mut SplitMix) -> String {
    let mut xml = String::from(r#"<robot name="random_chain"><link name="base"/>"#);
    let mut parent = "base".to_string();
    for i in 1..=n {
        if rng.chance(0.5) {
            let mount = format!("mount{i}");
            xml += &fixed_joint(rng, &format!("fix{i}"), &parent, &mount);
            let mass = if rng.chance(0.5) {
                inertial(rng)
            } else {
                String::new()
            };
            xml += &format!(r#"<link name="{mount}">{mass}</link>"#);
            parent = mount;
        }
        let link = format!("link{i}");
        xml += &format!(
            r#"<joint name="j{i}" type="revolute"><parent link="{parent}"/><child link="{link}"/>
               <origin xyz="{}" rpy="{}"/><axis xyz="{}"/>
               <limit lower="-3" upper="3" effort="1000" velocity="2"/></joint>
               <link name="{link}">{}</link>"#,
            xyz(rng.triple(-0.6, 0.6)),
            xyz(rng.triple(-3.0, 3.0)),
            xyz(unit_axis(rng)),
            inertial(rng),
        );
        parent = link;
    }
    xml += &fixed_joint(rng, "tip_joint", &parent, "tip");
    xml + r#"<link name="tip"/></robot>"#
}
