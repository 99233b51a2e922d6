//! The renderer's images, one entry per resource of the plan's image table, each made from
//! the plan's description of it (gpu_scene::conv::image): the table the executor maps a
//! pass's declared uses through, and that captures read. An image exists only where the plan
//! has its resource.

use crate::gpu::Image;
use crate::plan::resources::Resource;

#[derive(Default)]
pub struct FrameImages {
    entries: Vec<(Resource, Vec<Image>)>,
}

impl FrameImages {
    /// `resource`'s images, in the plan's order of them.
    pub fn insert(&mut self, resource: Resource, images: Vec<Image>) {
        self.entries.retain(|(r, _)| *r != resource);
        self.entries.push((resource, images));
    }

    /// The images of `resource`: none for the scene buffers, or for a resource the plan does
    /// not use.
    pub fn of(&self, resource: Resource) -> &[Image] {
        self.entries.iter().find(|(r, _)| *r == resource).map_or(&[], |(_, images)| images)
    }

    /// The one image of `resource`, where the plan has it.
    pub fn one(&self, resource: Resource) -> Option<&Image> {
        self.of(resource).first()
    }

    /// The colour target, which every plan has.
    pub fn colour(&self) -> &Image {
        self.one(Resource::HDR_COLOUR).expect("every plan has the colour target")
    }

    /// The depth buffer, which the plan makes for every pass that uses one.
    pub fn depth(&self) -> &Image {
        self.one(Resource::DEPTH).expect("the plan makes a depth buffer for every pass that uses one")
    }

    pub fn iter(&self) -> impl Iterator<Item = (Resource, &[Image])> {
        self.entries.iter().map(|(r, images)| (*r, images.as_slice()))
    }
}
