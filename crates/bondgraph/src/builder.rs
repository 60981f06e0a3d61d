//! The one way to make a [`BondGraph`]: collect elements, bonds, signal blocks and inputs, then
//! validate them all at once.

use crate::block::Block;
use crate::error::GraphError;
use crate::graph::{BondGraph, Element, ElementKind};
use crate::graph_validate;
use crate::ids::{BlockId, BondId, ElementId, InputId};

/// Collects elements, bonds, blocks and inputs, then validates them into a [`BondGraph`].
#[derive(Debug, Default)]
pub struct BondGraphBuilder {
    elements: Vec<Element>,
    bonds: Vec<(Option<String>, usize, usize, usize)>,
    blocks: Vec<(String, Block)>,
    inputs: Vec<String>,
}

impl BondGraphBuilder {
    /// An empty builder.
    pub fn new() -> Self {
        Self::default()
    }

    /// Adds an element.
    pub fn add(&mut self, name: impl Into<String>, kind: ElementKind) -> ElementId {
        self.elements.push(Element {
            name: name.into(),
            kind,
        });
        ElementId(self.elements.len() - 1)
    }

    /// Adds a 1-D bond from `from` to `to`, named `b<index>`.
    pub fn bond(&mut self, from: ElementId, to: ElementId) -> BondId {
        self.bond_n(from, to, 1)
    }

    /// Adds a bond of dimension `dim`, named `b<index>`.
    pub fn bond_n(&mut self, from: ElementId, to: ElementId, dim: usize) -> BondId {
        self.bonds.push((None, from.0, to.0, dim));
        BondId(self.bonds.len() - 1)
    }

    /// Adds a named bond of dimension `dim`.
    pub fn named_bond(
        &mut self,
        name: impl Into<String>,
        from: ElementId,
        to: ElementId,
        dim: usize,
    ) -> BondId {
        self.bonds.push((Some(name.into()), from.0, to.0, dim));
        BondId(self.bonds.len() - 1)
    }

    /// Adds a signal block.
    pub fn block(&mut self, name: impl Into<String>, block: Block) -> BlockId {
        self.blocks.push((name.into(), block));
        BlockId(self.blocks.len() - 1)
    }

    /// Declares a named scalar external input.
    pub fn input(&mut self, name: impl Into<String>) -> InputId {
        self.inputs.push(name.into());
        InputId(self.inputs.len() - 1)
    }

    /// Replaces an element's kind (used by builders that must create a bond before they can
    /// name it in a signal). Returns false for an unknown id.
    pub fn set_kind(&mut self, id: ElementId, kind: ElementKind) -> bool {
        match self.elements.get_mut(id.0) {
            Some(e) => {
                e.kind = kind;
                true
            }
            None => false,
        }
    }

    /// Replaces a block (used by builders that must create the bonds a block reads after the
    /// block itself). Returns false for an unknown id.
    pub fn set_block(&mut self, id: BlockId, block: Block) -> bool {
        match self.blocks.get_mut(id.0) {
            Some(b) => {
                b.1 = block;
                true
            }
            None => false,
        }
    }

    /// Validates everything and builds the immutable graph.
    pub fn build(self) -> Result<BondGraph, GraphError> {
        graph_validate::build(self.elements, self.bonds, self.blocks, self.inputs)
    }
}
