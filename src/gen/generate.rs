//! The generator: layout, rooms and doors, indents, tour, furniture, walls; one random stream
//! each, so a change in one stage does not reshuffle the others.

use super::furnish::furnish;
use super::indent::place_indents;
use super::layout::layout;
use super::rooms::{place_rooms, room_counts};
use super::tour::build_tour;
use super::walls::build_walls;
use super::{FloorPlan, GenError, GenSettings};
use crate::sim::stream;

impl FloorPlan {
    /// Generates the office floor of `seed`: the same settings and seed give the same plan.
    pub fn generate(s: &GenSettings, seed: u64) -> Result<FloorPlan, GenError> {
        let size_m = [s.width_m(), s.height_m()];
        let layout = layout(s, &mut stream(seed, "gen.layout"));
        let counts = room_counts(&layout, s)?;
        let placed = place_rooms(&layout, &counts, s, &mut stream(seed, "gen.rooms"));
        let indents = place_indents(
            &layout,
            &placed.rooms,
            &placed.room_bands,
            &placed.doors,
            s,
            &mut stream(seed, "gen.indents"),
        );
        let tour = build_tour(
            &layout,
            size_m,
            s.corridor_width_m,
            &placed.rooms,
            &placed.doors,
        );
        let (furniture, pillars) = if s.furniture {
            furnish(
                &placed.rooms,
                &tour.room_paths,
                &indents,
                &mut stream(seed, "gen.furniture"),
            )
        } else {
            (Vec::new(), Vec::new())
        };
        let walls = build_walls(
            &layout,
            size_m,
            &placed.rooms,
            &placed.room_bands,
            &placed.doors,
            &indents,
        );
        let mut junctions = layout.junctions.clone();
        junctions.extend(placed.junctions);
        junctions.sort_by(|a, b| {
            a.point_m[0]
                .total_cmp(&b.point_m[0])
                .then(a.point_m[1].total_cmp(&b.point_m[1]))
        });
        Ok(FloorPlan {
            seed,
            size_m,
            walls,
            corridors: layout.corridors,
            rooms: placed.rooms,
            doors: placed.doors,
            indents,
            junctions,
            furniture,
            pillars,
            start: tour.start,
            tour_m: tour.waypoints,
            room_visits: tour.room_visits,
        })
    }
}
