//! Workspaces kept between calls. A rayon task of a batch call takes its kernel's workspace
//! from the model's store at its start and gives it back at its end, so that once a model has
//! served as many tasks at a time as its calls run, a call builds no workspace at all. Building
//! one per task (a call of 4096 states runs in a dozen to 32 tasks or more on two threads) cost
//! an allocation and the zeroing of its buffers each time, and its first use ran on lines
//! not in cache. The store keeps one shelf per pool thread (by rayon's thread index, each on
//! its own cache line): a task takes from its thread's shelf first, so that a workspace goes
//! back to the core whose cache holds its buffers, and two threads do not contend for one lock.

use std::any::{Any, TypeId};
use std::fmt;
use std::ops::{Deref, DerefMut};
use std::sync::{Mutex, PoisonError};

use rnea_dynamics::{Motors, RneaOptions};

/// Shelves: threads of index i and i + SHELVES share one.
const SHELVES: usize = 8;

/// Most workspaces a shelf keeps: a workspace given back to a full shelf pushes out the one
/// given back longest ago, so that the kinds in use stay (a program calling a few kernels from
/// both a pool and its own thread keeps one of each).
const KEPT: usize = 8;

/// A workspace's kind: its type, and which options it was built for (`variant`).
type Key = (TypeId, u32);

/// The workspaces of one shelf, on a cache line of its own. Its list holds room for
/// [`KEPT`] from the start, so that giving a workspace back never allocates (which thread's
/// shelf a workspace goes back to is the scheduler's choice).
#[repr(align(128))]
struct Shelf(Mutex<Vec<(Key, Box<dyn Any + Send>)>>);

impl Default for Shelf {
    fn default() -> Self {
        Self(Mutex::new(Vec::with_capacity(KEPT)))
    }
}

impl Shelf {
    /// The kept workspace of kind `key` last given back to this shelf, if any (the others
    /// keep their order, oldest first).
    fn take(&self, key: Key) -> Option<Box<dyn Any + Send>> {
        let mut free = self.0.lock().unwrap_or_else(PoisonError::into_inner);
        free.iter().rposition(|(k, _)| *k == key).map(|i| free.remove(i).1)
    }

    fn len(&self) -> usize {
        self.0.lock().unwrap_or_else(PoisonError::into_inner).len()
    }
}

/// The shelf of the calling thread: its index in the rayon pool it runs in (0 outside one).
fn own_shelf() -> usize {
    #[cfg(feature = "parallel")]
    let index = rayon::current_thread_index().unwrap_or(0);
    #[cfg(not(feature = "parallel"))]
    let index = 0;
    index % SHELVES
}

/// The workspaces a [`BatchModel`](crate::BatchModel) keeps between calls.
#[derive(Default)]
pub(crate) struct Workspaces {
    shelves: [Shelf; SHELVES],
}

impl Workspaces {
    /// A workspace of type `W` built for `variant` (see [`variant`]): one given back earlier,
    /// to this thread's shelf first, else to another's, else `init()`'s.
    pub(crate) fn lease<W: Any + Send>(&self, variant: u32, init: impl FnOnce() -> W) -> Lease<'_, W> {
        let key = (TypeId::of::<W>(), variant);
        let own = own_shelf();
        let kept = (0..SHELVES).find_map(|i| self.shelves[(own + i) % SHELVES].take(key));
        let w = kept.and_then(|b| b.downcast::<W>().ok()).unwrap_or_else(|| Box::new(init()));
        Lease { w: Some(w), key, home: self }
    }

    /// How many workspaces are kept now.
    fn len(&self) -> usize {
        self.shelves.iter().map(Shelf::len).sum()
    }
}

impl fmt::Debug for Workspaces {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "Workspaces({} kept)", self.len())
    }
}

/// The variant key of a workspace built for `opts`.
pub(crate) fn variant(opts: RneaOptions) -> u32 {
    let motors = match opts.motors {
        Motors::Model => 0,
        Motors::None => 1,
    };
    u32::from(opts.gravity) | u32::from(opts.friction) << 1 | motors << 2
}

/// The variant key of a workspace built for `motors` alone (the CRBA's).
pub(crate) fn motors_variant(motors: Motors) -> u32 {
    variant(RneaOptions { gravity: false, friction: false, motors })
}

/// A workspace taken from [`Workspaces`], given back when dropped.
pub(crate) struct Lease<'a, W: Any + Send> {
    w: Option<Box<W>>,
    key: Key,
    home: &'a Workspaces,
}

impl<W: Any + Send> Deref for Lease<'_, W> {
    type Target = W;
    fn deref(&self) -> &W {
        // `w` is `Some` until the lease is dropped
        self.w.as_deref().unwrap_or_else(|| unreachable!())
    }
}

impl<W: Any + Send> DerefMut for Lease<'_, W> {
    fn deref_mut(&mut self) -> &mut W {
        self.w.as_deref_mut().unwrap_or_else(|| unreachable!())
    }
}

impl<W: Any + Send> Drop for Lease<'_, W> {
    fn drop(&mut self) {
        if let Some(w) = self.w.take() {
            let shelf = &self.home.shelves[own_shelf()];
            let mut free = shelf.0.lock().unwrap_or_else(PoisonError::into_inner);
            if free.len() == KEPT {
                // the oldest goes; dropped outside the lock
                let oldest = free.remove(0);
                free.push((self.key, w));
                drop(free);
                drop(oldest);
                return;
            }
            free.push((self.key, w));
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_workspace_given_back_is_taken_again_by_its_kind_only() {
        let home = Workspaces::default();
        {
            let mut a = home.lease(0, || vec![1.0_f64; 3]);
            a[0] = 7.0;
        }
        assert_eq!(home.len(), 1);
        // another variant, another type: built anew
        assert_eq!(home.lease(1, || vec![2.0_f64; 3])[0], 2.0);
        assert_eq!(home.lease(0, || vec![0_u8; 3])[0], 0);
        // the same kind: the one given back, as it was left
        assert_eq!(home.lease(0, || vec![0.0_f64; 3])[0], 7.0);
        // two at once: one kept, one built
        let (x, y) = (home.lease(0, || vec![0.0_f64; 3]), home.lease(0, || vec![0.0_f64; 3]));
        assert_eq!((x[0], y[0]), (7.0, 0.0));
    }

    #[test]
    fn no_more_than_kept_are_kept() {
        // outside a rayon pool every lease goes back to shelf 0
        let home = Workspaces::default();
        // room for all of them from the start: a lease given back never grows a shelf's list
        let room = |home: &Workspaces| home.shelves.iter().map(|s| s.0.lock().unwrap().capacity()).min();
        assert_eq!(room(&home), Some(KEPT));
        let leases: Vec<_> = (0..KEPT + 5).map(|_| home.lease(0, || 0_u32)).collect();
        drop(leases);
        assert_eq!(room(&home), Some(KEPT));
        assert_eq!(home.len(), KEPT);
        assert_eq!(home.shelves[0].len(), KEPT);
        // a kind given back to the full shelf stays, in place of the oldest
        drop(home.lease(0, || 5_u8));
        assert_eq!(home.len(), KEPT);
        let kept = home.lease(0, || 6_u8);
        assert_eq!((*kept, home.shelves[0].len()), (5, KEPT - 1));
    }

    #[cfg(feature = "parallel")]
    #[test]
    fn a_thread_takes_back_what_it_gave_and_else_another_shelfs() {
        let home = Workspaces::default();
        let pool = rayon::ThreadPoolBuilder::new().num_threads(2).build().unwrap();
        // shelf i holds one marked i
        let key = (TypeId::of::<usize>(), 0);
        for i in 0..2 {
            home.shelves[i].0.lock().unwrap().push((key, Box::new(i)));
        }
        // each thread its own, even with both at it at once
        let mine = pool.broadcast(|c| (c.index(), *home.lease(0, || 99_usize)));
        assert_eq!(mine, [(0, 0), (1, 1)]);
        // shelf 1 emptied: thread 1 takes shelf 0's rather than building one
        drop(home.shelves[1].take(key));
        let got = pool.broadcast(|c| (c.index() == 1).then(|| *home.lease(0, || 99_usize)));
        assert_eq!(got, [None, Some(0)]);
        assert_eq!((home.shelves[0].len(), home.shelves[1].len()), (0, 1));
    }

    #[test]
    fn variants_tell_the_options_apart() {
        let all: Vec<u32> = [true, false]
            .into_iter()
            .flat_map(|gravity| {
                [true, false].into_iter().flat_map(move |friction| {
                    [Motors::Model, Motors::None]
                        .into_iter()
                        .map(move |motors| variant(RneaOptions { gravity, friction, motors }))
                })
            })
            .collect();
        let mut unique = all.clone();
        unique.sort_unstable();
        unique.dedup();
        assert_eq!(unique.len(), all.len());
    }
}
