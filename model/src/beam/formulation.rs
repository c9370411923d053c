//! Choice of collapse-moment formulation (Sec. 2.3.1), a scene setting.

use serde::{Deserialize, Serialize};

/// Collapse-moment formulation of Sec. 2.3.1 of the thesis.
///
/// Membrane formulations (no bending stiffness of the wall, zero moment at zero pressure):
/// Stein, Wielgosz. Shell formulations: Brazier, Wood, Baruch, Wood & Baruch, Zender, NASA
/// SP-8007, Veldman. The design rule of the thesis is Wielgosz's M_c/2 (Sec. 3.2.1),
/// hence the default.
///
/// Serialised with lower-case snake names: `"stein"`, `"wielgosz"`, `"brazier"`, `"wood"`,
/// `"baruch"`, `"wood_baruch"`, `"zender"`, `"nasa"`, `"veldman"`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Formulation {
    /// Stein (1961), true membrane, Eq. (2.4): M_c = π p r³.
    Stein,
    /// Wielgosz (2002), Eq. (2.5): M_c = (π/4) π p r³. The thesis design rule.
    #[default]
    Wielgosz,
    /// Brazier (1927), unpressurised isotropic shell, Eq. (2.6).
    Brazier,
    /// Wood (1958), Brazier with internal pressure, Eq. (2.7).
    Wood,
    /// Baruch, Brazier for an orthotropic shell, Eq. (2.8).
    Baruch,
    /// Wood & Baruch combined, Eq. (2.9).
    WoodBaruch,
    /// Zender (1962), semi-empirical, Eq. (2.10).
    Zender,
    /// NASA SP-8007 (1968), Eqs. (2.11)–(2.13), with Δγ =
    /// [`NASA_DEFAULT_DELTA_GAMMA`](super::collapse::NASA_DEFAULT_DELTA_GAMMA).
    Nasa,
    /// Veldman (2005), Eq. (2.14): Wielgosz membrane term plus Wood & Baruch shell term.
    Veldman,
}

impl Formulation {
    /// Every formulation, in the order of the thesis equations (2.4)–(2.14).
    pub const ALL: [Formulation; 9] = [
        Formulation::Stein,
        Formulation::Wielgosz,
        Formulation::Brazier,
        Formulation::Wood,
        Formulation::Baruch,
        Formulation::WoodBaruch,
        Formulation::Zender,
        Formulation::Nasa,
        Formulation::Veldman,
    ];

    /// The serialised (lower-case snake) name, e.g. `"wood_baruch"`.
    pub fn name(self) -> &'static str {
        match self {
            Formulation::Stein => "stein",
            Formulation::Wielgosz => "wielgosz",
            Formulation::Brazier => "brazier",
            Formulation::Wood => "wood",
            Formulation::Baruch => "baruch",
            Formulation::WoodBaruch => "wood_baruch",
            Formulation::Zender => "zender",
            Formulation::Nasa => "nasa",
            Formulation::Veldman => "veldman",
        }
    }

    /// The thesis equation(s) of this formulation, e.g. `"2.5"`.
    pub fn equation(self) -> &'static str {
        match self {
            Formulation::Stein => "2.4",
            Formulation::Wielgosz => "2.5",
            Formulation::Brazier => "2.6",
            Formulation::Wood => "2.7",
            Formulation::Baruch => "2.8",
            Formulation::WoodBaruch => "2.9",
            Formulation::Zender => "2.10",
            Formulation::Nasa => "2.11-2.13",
            Formulation::Veldman => "2.14",
        }
    }

    /// True for the membrane formulations (Stein, Wielgosz), which carry no moment at p = 0.
    pub fn is_membrane(self) -> bool {
        matches!(self, Formulation::Stein | Formulation::Wielgosz)
    }

    /// Parses a serialised name (`"wood_baruch"`, ...); `None` if unknown.
    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|f| f.name() == name)
    }
}

impl std::fmt::Display for Formulation {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[derive(Serialize, Deserialize)]
    struct Scene {
        formulation: Formulation,
    }

    #[test]
    fn names_serde_default() {
        assert_eq!(Formulation::default(), Formulation::Wielgosz);
        let mut names: Vec<&str> = Formulation::ALL.iter().map(|f| f.name()).collect();
        assert_eq!(
            names,
            [
                "stein",
                "wielgosz",
                "brazier",
                "wood",
                "baruch",
                "wood_baruch",
                "zender",
                "nasa",
                "veldman"
            ]
        );
        names.sort_unstable();
        names.dedup();
        assert_eq!(names.len(), 9);
        for f in Formulation::ALL {
            let text = toml::to_string(&Scene { formulation: f }).unwrap();
            assert_eq!(text.trim(), format!("formulation = \"{}\"", f.name()));
            let back: Scene = toml::from_str(&text).unwrap();
            assert_eq!(back.formulation, f);
            assert_eq!(Formulation::from_name(f.name()), Some(f));
            assert_eq!(f.to_string(), f.name());
        }
        assert!(toml::from_str::<Scene>("formulation = \"WoodBaruch\"").is_err());
        assert_eq!(Formulation::from_name("nope"), None);
        assert!(Formulation::Stein.is_membrane() && !Formulation::Veldman.is_membrane());
    }
}
