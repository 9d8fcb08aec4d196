//! Stated per-link added-mass moments (`added_mass = [...]` on every link) and the
//! writer `Vehicle::to_toml`.

use geometry::Vehicle;

#[test]
fn written_files_read_back_and_stated_moments_replace_the_depth_profile() {
    let v = Vehicle::vcuuv();
    let back = Vehicle::from_toml_str(&v.to_toml(), "written").unwrap();
    assert_eq!(back.links, v.links);
    assert_eq!(back.gait, v.gait);
    assert_eq!(back.depth, v.depth);
    assert!(back.added_mass.is_none());
    let mut moments = v.link_moments();
    moments[2].m1 *= 1.5;
    let stated = Vehicle {
        added_mass: Some(moments.clone()),
        ..v.clone()
    };
    let read = Vehicle::from_toml_str(&stated.to_toml(), "stated").unwrap();
    assert_eq!(read.link_moments(), moments);
    assert_ne!(read.link_moments(), v.link_moments());
}

#[test]
fn stated_moments_are_all_or_none_five_and_non_negative() {
    let v = Vehicle {
        added_mass: Some(Vehicle::vcuuv().link_moments()),
        ..Vehicle::vcuuv()
    };
    let text = v.to_toml();
    // Drop the second link's moments.
    let mut seen = 0;
    let partial: String = text
        .lines()
        .filter(|l| {
            if l.starts_with("added_mass") {
                seen += 1;
                seen != 2
            } else {
                true
            }
        })
        .collect::<Vec<_>>()
        .join("\n");
    let e = Vehicle::from_toml_str(&partial, "p.toml")
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("links[1].added_mass") && e.contains("missing"),
        "{e}"
    );
    let first = text.find("added_mass = [").unwrap();
    let mut bad = text.clone();
    bad.insert_str(first + "added_mass = [".len(), "-1.0, ");
    let e = Vehicle::from_toml_str(&bad, "n.toml")
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("links[0].added_mass") && e.contains("five"),
        "{e}"
    );
    let negative = text.replacen("added_mass = [", "added_mass = [-", 1);
    let e = Vehicle::from_toml_str(&negative, "n.toml")
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("links[0].added_mass[0]") && e.contains("negative"),
        "{e}"
    );
}
