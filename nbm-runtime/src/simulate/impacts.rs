//! What the unilateral elements did (docs/model.md, "Contact"): each landing with the largest
//! force that followed it, and per branch the flights, impacts and seatings over a window.

use alloc::vec::Vec;
use core::f64::consts::TAU;

use nalgebra::allocator::Allocator;
use nalgebra::{DefaultAllocator, Dim};

use super::{Crossing, Direction, EventSource, Sample, Simulation};
use crate::contact::Switch;
use crate::integrate::Integrator;
use crate::model::System;

/// A unilateral element engaging (a follower landing on its cam, a valve on its seat) and the
/// largest force it transmitted before it released again.
#[cfg_attr(feature = "std", derive(serde::Serialize, serde::Deserialize))]
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Impact {
    /// Index into `System::switches`.
    pub switch: usize,
    pub landing: Crossing,
    /// The largest transmitted force (N) from the landing to the release, over the
    /// integrator's steps and the samples.
    pub peak_force: f64,
}

/// A follower's flight: from lifting off its cam to landing on it again.
#[cfg_attr(feature = "std", derive(serde::Serialize, serde::Deserialize))]
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Separation {
    pub lift_off: Crossing,
    /// `None` when the follower is still in flight at the end of the window.
    pub landing: Option<Crossing>,
    /// The largest gap between cam and follower (m), over the samples of the flight.
    pub largest_gap: f64,
    /// Whether the branch's valve rests on its seat at the lift-off: then the lash opens as it
    /// should on the base circle, and the follower does not jump.
    pub seated: bool,
}

/// A unilateral contact over a window.
#[cfg_attr(feature = "std", derive(serde::Serialize, serde::Deserialize))]
#[derive(Clone, Debug, PartialEq)]
pub struct ContactSummary {
    /// Every flight that began in the window.
    pub separations: Vec<Separation>,
    /// Landings per revolution of the motor.
    pub impacts_per_revolution: f64,
    /// The largest force after a landing (N).
    pub peak_impact_force: Option<f64>,
    /// The largest landing velocity, the rate at which the follower closes on the cam (m/s).
    pub landing_velocity: Option<f64>,
    /// Switches the driver stepped over because they came too fast (chattering).
    pub chattering: usize,
}

/// A seat over a window.
#[cfg_attr(feature = "std", derive(serde::Serialize, serde::Deserialize))]
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SeatSummary {
    /// Landings on the seat per revolution: 1 for a valve that closes cleanly.
    pub landings_per_revolution: f64,
    /// Landings beyond the first after each opening by the cam, per revolution.
    pub bounces_per_revolution: f64,
    /// The largest seating velocity (m/s).
    pub seating_velocity: Option<f64>,
    pub chattering: usize,
}

impl<D: Dim, M: System<D> + ?Sized, I: Integrator<D>> Simulation<'_, D, M, I>
where
    DefaultAllocator: Allocator<D> + Allocator<D, D>,
{
    /// Every landing of a unilateral element so far, in time order.
    pub fn impacts(&self) -> &[Impact] {
        &self.impacts
    }

    /// Opens an impact at each landing among `crossings`, then raises the peak of each open one
    /// by the force at the current state.
    pub(super) fn track_impacts(&mut self, crossings: &[Crossing]) {
        for crossing in crossings {
            if let (EventSource::Unilateral { .. }, Direction::Rising, Some(switch)) = (
                crossing.source,
                crossing.direction,
                self.switch_of(crossing),
            ) {
                self.impacts.push(Impact {
                    switch,
                    landing: *crossing,
                    peak_force: 0.0,
                });
                self.open_impacts[switch] = Some(self.impacts.len() - 1);
            }
        }
        for switch in 0..self.open_impacts.len() {
            let Some(open) = self.open_impacts[switch] else {
                continue;
            };
            let state = self.model.engagement(switch, &self.state.q, &self.state.qd);
            if state.engaged() {
                let impact = &mut self.impacts[open];
                impact.peak_force = impact.peak_force.max(state.transmitted());
            } else if crossings
                .iter()
                .any(|c| c.direction == Direction::Falling && self.switch_of(c) == Some(switch))
            {
                self.open_impacts[switch] = None;
            }
        }
    }

    /// The index in `System::switches` of a unilateral element's crossing.
    fn switch_of(&self, crossing: &Crossing) -> Option<usize> {
        let EventSource::Unilateral { element, .. } = crossing.source else {
            return None;
        };
        self.index_of(element)
    }

    /// The index of `element` in `System::switches`.
    fn index_of(&self, element: Switch) -> Option<usize> {
        self.model.switches().iter().position(|&s| s == element)
    }

    /// The crossings of unilateral element `element`, in time order.
    fn crossings_of(&self, element: Switch) -> impl DoubleEndedIterator<Item = &Crossing> {
        self.crossings().iter().filter(
            move |c| matches!(c.source, EventSource::Unilateral { element: e, .. } if e == element),
        )
    }

    /// The switches of `element` in `[from, to]` that the driver stepped over (chattering).
    fn chattering(&self, element: Switch, (from, to): (f64, f64)) -> usize {
        self.crossings_of(element)
            .filter(|c| c.chatter && (from..=to).contains(&c.t))
            .count()
    }

    /// The unilateral contact of cam `cam` over the window `[from, to]` of `window`'s samples.
    pub(super) fn contact_summary(
        &self,
        cam: usize,
        window: &[Sample<D>],
        (from, to): (f64, f64),
    ) -> Option<ContactSummary> {
        let element = Switch::Contact { cam };
        let switch = self.index_of(element)?;
        let crossings: Vec<&Crossing> = self.crossings_of(element).collect();
        let separations = crossings
            .iter()
            .enumerate()
            .filter(|(_, c)| c.direction == Direction::Falling && (from..=to).contains(&c.t))
            .map(|(k, &&lift_off)| {
                let landing = crossings[k + 1..]
                    .iter()
                    .find(|c| c.direction == Direction::Rising)
                    .map(|&&c| c);
                let until = landing.map_or(f64::INFINITY, |c| c.t);
                let largest_gap = window
                    .iter()
                    .filter(|s| s.t >= lift_off.t && s.t <= until)
                    .filter_map(|s| s.gaps.get(switch).copied())
                    .fold(0.0, f64::max);
                Separation {
                    lift_off,
                    landing,
                    largest_gap,
                    seated: self.seated_at(cam, lift_off.t),
                }
            })
            .collect();
        let landings = self.landings(switch, (from, to));
        Some(ContactSummary {
            separations,
            impacts_per_revolution: landings.len() as f64 / self.revolutions_in(window),
            peak_impact_force: landings.iter().map(|i| i.peak_force).reduce(f64::max),
            landing_velocity: landings
                .iter()
                .filter_map(|i| i.landing.rate)
                .reduce(f64::max),
            chattering: self.chattering(element, (from, to)),
        })
    }

    /// The seat of the branch of cam `cam` over the window.
    pub(super) fn seat_summary(
        &self,
        cam: usize,
        window: &[Sample<D>],
        (from, to): (f64, f64),
    ) -> Option<SeatSummary> {
        let element = Switch::Seat { cam };
        let switch = self.index_of(element)?;
        let landings = self.landings(switch, (from, to));
        let revolutions = self.revolutions_in(window);
        // The cam opens the valve once a revolution: every landing beyond that is a bounce.
        let per_revolution = landings.len() as f64 / revolutions;
        Some(SeatSummary {
            landings_per_revolution: per_revolution,
            bounces_per_revolution: (per_revolution - 1.0).max(0.0),
            seating_velocity: landings
                .iter()
                .filter_map(|i| i.landing.rate)
                .reduce(f64::max),
            chattering: self.chattering(element, (from, to)),
        })
    }

    /// Every time a follower left its cam so far (bilateral: would have left), but the lash
    /// opening while its valve rests on its seat.
    pub fn contact_losses(&self) -> impl Iterator<Item = &Crossing> {
        self.crossings().iter().filter(|c| {
            let cam = c
                .source
                .branch()
                .and_then(|branch| self.model.cam_branches().iter().position(|&b| b == branch));
            c.is_contact_loss() && !cam.is_some_and(|cam| self.seated_at(cam, c.t))
        })
    }

    /// Whether the seat of the branch of cam `cam` holds its valve at time `t`: it landed last
    /// before `t`, or, with no switch of it before `t`, it touched at the start.
    pub(super) fn seated_at(&self, cam: usize, t: f64) -> bool {
        let element = Switch::Seat { cam };
        let Some(switch) = self.index_of(element) else {
            return false;
        };
        let last = self.crossings_of(element).rev().find(|c| c.t <= t);
        match last {
            Some(crossing) => crossing.direction == Direction::Rising,
            None => self.start_gaps.get(switch).is_some_and(|&gap| gap == 0.0),
        }
    }

    fn landings(&self, switch: usize, (from, to): (f64, f64)) -> Vec<&Impact> {
        self.impacts
            .iter()
            .filter(|i| i.switch == switch && (from..=to).contains(&i.landing.t))
            .collect()
    }

    /// The motor revolutions the window's samples span (at least a sliver, never 0).
    fn revolutions_in(&self, window: &[Sample<D>]) -> f64 {
        let span = match (window.first(), window.last()) {
            (Some(first), Some(last)) => (last.angle - first.angle) / TAU,
            _ => 0.0,
        };
        span.max(f64::EPSILON)
    }
}
