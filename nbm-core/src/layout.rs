//! The structure of a valid n-BM: which elements exist, their coordinates and how they connect.
//!
//! Coordinates follow docs/model.md, "Coordinates": `q = [φ0 | S1 stations | S2 main masses |
//! S3 additional masses | S4 bending]`, each block by branch, then by position in the branch's
//! chain from the cam outwards.

use crate::coordinate::{Coordinate, Kind};

/// What one branch column of DE (and MVE) asks for.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct BranchLayout {
    /// S1 stations (shaft segments with their inertia) this branch adds to the driver shaft.
    pub stations: usize,
    /// S2 main masses; the branch has a cam when this is at least 1.
    pub mains: usize,
    /// S3 additional masses.
    pub additionals: usize,
    /// Whether the cam station bends (S4).
    pub bending: bool,
    /// 1-based index of the main mass the additional chain hangs on (the last one by default).
    pub anchor: usize,
}

/// An S1 station: a shaft segment from the previous station plus the inertia it leads into.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Station {
    pub branch: usize,
    /// 1-based position in the branch.
    pub index: usize,
    pub coord: usize,
}

/// The cam of a branch with main masses.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Cam {
    pub branch: usize,
    /// Coordinate of the shaft station carrying the cam (0 is the motor).
    pub station: usize,
    /// Coordinate of the bending deflection under this cam, if the cam station bends.
    pub bending: Option<usize>,
}

/// An S2 main mass with the chain element from the previous point and its closing spring.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Main {
    pub branch: usize,
    pub index: usize,
    pub coord: usize,
    /// Index into [`Layout::cams`].
    pub cam: usize,
}

/// An S3 additional mass with the element from the previous point of its chain.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Additional {
    pub branch: usize,
    pub index: usize,
    pub coord: usize,
    pub cam: usize,
    /// Index into [`Layout::mains`] of the main mass the chain hangs on.
    pub anchor: usize,
}

/// An S4 bending station under a cam.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Bending {
    pub branch: usize,
    pub coord: usize,
    pub cam: usize,
}

/// The structure of a valid descriptor. Built by [`crate::validate::validate`].
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Layout {
    /// One entry per branch column; `branches[j - 1]` is branch j.
    pub branches: Vec<BranchLayout>,
    /// Whether DE has the fourth (S4) row.
    pub four_rows: bool,
    /// Coordinate names in order (docs/model.md, "Coordinates"), written from
    /// `coordinate_layout`.
    pub coordinates: Vec<String>,
    /// What each coordinate is, in the same order.
    pub coordinate_layout: Vec<Coordinate>,
    /// S1 stations, in series order (coordinates 1..=stations.len()).
    pub stations: Vec<Station>,
    pub cams: Vec<Cam>,
    pub mains: Vec<Main>,
    pub additionals: Vec<Additional>,
    pub bendings: Vec<Bending>,
}

impl Layout {
    /// Builds the layout of branches that already satisfy every DE and MVE rule.
    pub fn new(branches: Vec<BranchLayout>, four_rows: bool) -> Layout {
        let station_count: usize = branches.iter().map(|b| b.stations).sum();
        let main_count: usize = branches.iter().map(|b| b.mains).sum();
        let additional_count: usize = branches.iter().map(|b| b.additionals).sum();
        let mut layout = Layout {
            branches: branches.clone(),
            four_rows,
            coordinates: Vec::new(),
            coordinate_layout: vec![Coordinate::MOTOR],
            stations: Vec::new(),
            cams: Vec::new(),
            mains: Vec::new(),
            additionals: Vec::new(),
            bendings: Vec::new(),
        };
        let first_main = 1 + station_count;
        let first_additional = first_main + main_count;
        let first_bending = first_additional + additional_count;
        let coordinate = |kind, branch, index, count| Coordinate {
            kind,
            branch,
            index,
            count,
        };

        // Pass 1: stations, and which station each branch's cam sits on.
        let mut last_station = 0;
        let mut cam_station = Vec::with_capacity(branches.len());
        for (j0, b) in branches.iter().enumerate() {
            for i in 1..=b.stations {
                last_station += 1;
                layout.stations.push(Station {
                    branch: j0 + 1,
                    index: i,
                    coord: last_station,
                });
                layout
                    .coordinate_layout
                    .push(coordinate(Kind::Station, j0 + 1, i, b.stations));
            }
            cam_station.push(last_station);
        }

        // Pass 2: cams, main masses, additional masses and bending, each block in branch order.
        let mut bending_coord = first_bending;
        for (j0, b) in branches.iter().enumerate() {
            if b.mains == 0 {
                continue;
            }
            let bending = b.bending.then(|| {
                bending_coord += 1;
                bending_coord - 1
            });
            layout.cams.push(Cam {
                branch: j0 + 1,
                station: cam_station[j0],
                bending,
            });
        }
        let mut main_coordinates = Vec::new();
        let mut additional_coordinates = Vec::new();
        let mut bending_coordinates = Vec::new();
        for (cam_index, cam) in layout.cams.iter().enumerate() {
            let b = branches[cam.branch - 1];
            let first_main_of_branch = layout.mains.len();
            for i in 1..=b.mains {
                layout.mains.push(Main {
                    branch: cam.branch,
                    index: i,
                    coord: first_main + layout.mains.len(),
                    cam: cam_index,
                });
                main_coordinates.push(coordinate(Kind::Main, cam.branch, i, b.mains));
            }
            for i in 1..=b.additionals {
                layout.additionals.push(Additional {
                    branch: cam.branch,
                    index: i,
                    coord: first_additional + layout.additionals.len(),
                    cam: cam_index,
                    anchor: first_main_of_branch + b.anchor - 1,
                });
                additional_coordinates.push(coordinate(
                    Kind::Additional,
                    cam.branch,
                    i,
                    b.additionals,
                ));
            }
            if let Some(coord) = cam.bending {
                layout.bendings.push(Bending {
                    branch: cam.branch,
                    coord,
                    cam: cam_index,
                });
                bending_coordinates.push(coordinate(Kind::Bending, cam.branch, 1, 1));
            }
        }
        layout.coordinate_layout.extend(main_coordinates);
        layout.coordinate_layout.extend(additional_coordinates);
        layout.coordinate_layout.extend(bending_coordinates);
        layout.coordinates = layout
            .coordinate_layout
            .iter()
            .map(Coordinate::to_string)
            .collect();
        layout
    }

    /// Number of degrees of freedom, N.
    pub fn dof(&self) -> usize {
        self.coordinates.len()
    }

    /// The number of branches, n.
    pub fn branch_count(&self) -> usize {
        self.branches.len()
    }

    /// The DE matrix of this structure (3 rows, or 4 with bending).
    pub fn de(&self) -> Vec<Vec<u32>> {
        let rows = if self.four_rows { 4 } else { 3 };
        (0..rows)
            .map(|k| {
                let mut row = vec![u32::from(k == 0)];
                row.extend(self.branches.iter().map(|b| match k {
                    0 => b.stations as u32,
                    1 => b.mains as u32,
                    2 => b.additionals as u32,
                    _ => u32::from(b.bending),
                }));
                row
            })
            .collect()
    }

    /// The MVE matrix, where some additional chain hangs on a main mass other than the last.
    pub fn mve(&self) -> Option<Vec<Vec<u32>>> {
        let anchors: Vec<u32> = std::iter::once(0)
            .chain(self.branches.iter().map(|b| {
                if b.additionals > 0 && b.anchor != b.mains {
                    b.anchor as u32
                } else {
                    0
                }
            }))
            .collect();
        anchors.iter().any(|&a| a > 0).then(|| {
            let zeros = vec![0; anchors.len()];
            let mut mve = vec![zeros.clone(), zeros.clone(), anchors];
            if self.four_rows {
                mve.push(zeros);
            }
            mve
        })
    }

    /// The structure as a descriptor's `de:` (and `mve:`) lines, which load back to this layout.
    pub fn descriptor_yaml(&self) -> String {
        let mut yaml = format!("de: {:?}\n", self.de());
        if let Some(mve) = self.mve() {
            yaml.push_str(&format!("mve: {mve:?}\n"));
        }
        yaml
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn typical(mains: usize, additionals: usize, bending: bool) -> BranchLayout {
        BranchLayout {
            stations: 1,
            mains,
            additionals,
            bending,
            anchor: mains.max(1),
        }
    }

    #[test]
    fn the_structure_writes_back_as_the_descriptor_it_came_from() {
        let mut long = typical(3, 2, true);
        long.anchor = 2;
        let layout = Layout::new(vec![long, typical(1, 0, true)], true);
        assert_eq!(layout.de(), [[1, 1, 1], [0, 3, 1], [0, 2, 0], [0, 1, 1]]);
        assert_eq!(
            layout.mve(),
            Some(vec![
                vec![0, 0, 0],
                vec![0, 0, 0],
                vec![0, 2, 0],
                vec![0, 0, 0]
            ])
        );
        let reloaded = crate::yaml::load(&layout.descriptor_yaml()).unwrap().layout;
        assert_eq!(reloaded, layout);
    }

    #[test]
    fn table1_e_names_two_main_masses_with_indices() {
        let layout = Layout::new(vec![typical(2, 0, false), typical(1, 1, false)], false);
        assert_eq!(
            layout.coordinates,
            ["phi0", "phi1", "phi2", "y1.1", "y1.2", "y2", "z2"]
        );
        assert_eq!(layout.additionals[0].anchor, 2);
    }

    #[test]
    fn cam_without_own_station_sits_on_the_last_station_before_it() {
        let no_station = BranchLayout {
            stations: 0,
            ..typical(1, 0, false)
        };
        let layout = Layout::new(vec![no_station, typical(1, 0, false), no_station], false);
        let stations: Vec<usize> = layout.cams.iter().map(|c| c.station).collect();
        assert_eq!(stations, [0, 1, 1]);
    }
}
