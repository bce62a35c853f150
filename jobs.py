"""Long work in steps: the furnace test, the lookdev comparison and Match Cycles Lighting.

A job is a generator that yields ``(done, total, what)`` before each long step (a render, a
bake) and returns its result; closing it undoes everything it did so far (its ``try``/``finally``
and ``with`` blocks run), so the file and its settings are exactly as before. Headless (a
command line, ``--background``) or from a script an operator runs its job to the end at once
(``run``); with a window it runs one step per timer event, the status bar saying what runs and
how far it is, and Esc cancels it between steps (``Steps``)."""

import contextlib

import bpy
from bpy.app.translations import pgettext_iface as iface_

# the data-blocks a job may make: scenes and what they hold, materials, node groups, the LUT image
_MADE = ("scenes", "objects", "meshes", "cameras", "lights", "curves", "materials", "worlds", "node_groups",
         "images", "actions")


def run(job, on_step=lambda done, total, what: None):
    """Every step of ``job``, ``on_step`` told of each before it runs; its result."""
    while True:
        try:
            on_step(*next(job))
        except StopIteration as stop:
            return stop.value


class Counter:
    """A job's steps, counted: ``next(what)`` is what the job yields before its next step."""

    def __init__(self, total):
        self.done, self.total = 0, total

    def next(self, what):
        step = (self.done, max(self.total, self.done + 1), what)
        self.done += 1
        return step


@contextlib.contextmanager
def new_data_kept_if_whole():
    """Every data-block made inside the ``with`` is removed again unless the block called the
    function it was given (the job was whole): a job closed early leaves the file as it was."""
    before = {kind: set(getattr(bpy.data, kind)) for kind in _MADE}
    whole = []
    try:
        yield lambda: whole.append(True)
    finally:
        if not whole:
            for kind in _MADE:
                collection = getattr(bpy.data, kind)
                for block in [b for b in collection if b not in before[kind]]:
                    collection.remove(block)


class Steps:
    """For an operator whose ``execute`` returns ``self.start(context, job)`` and whose
    ``finish(context, result)`` reports the job's result and returns the operator's status.
    Started from the interface (``invoke``, its dialog confirmed) the job runs modal; called
    from a script, redone from the Adjust Last Operation panel or headless it runs to its end
    before ``execute`` returns, as any operator's ``execute`` does."""

    failures = ()  # the errors a job stops on with a message for the user (it has undone itself)
    failure_message = "{}"

    def invoke(self, context, event):
        self._modal = True
        return context.window_manager.invoke_props_dialog(self)

    def start(self, context, job):
        modal = getattr(self, "_modal", False) and not bpy.app.background and context.window is not None
        self._modal, self._job, self._shown = False, job, modal
        if not modal:
            while (status := self._step(context)) is None:
                pass
            return status
        wm = context.window_manager
        self._timer = wm.event_timer_add(0.05, window=context.window)
        wm.modal_handler_add(self)
        wm.progress_begin(0, 1)
        return {"RUNNING_MODAL"}

    def modal(self, context, event):
        if event.type == "ESC":
            try:
                self._job.close()
            finally:
                self._end(context)
            self.report({"WARNING"}, iface_("{} cancelled: everything is as it was").format(iface_(self.bl_label)))
            return {"CANCELLED"}
        if event.type != "TIMER":
            return {"RUNNING_MODAL"}  # nothing else reaches Blender meanwhile: the scene stays as the job found it
        try:
            status = self._step(context)
        except BaseException:  # the job has undone itself on the way out
            self._end(context)
            raise
        if status is not None:
            self._end(context)
        return status or {"RUNNING_MODAL"}

    def _step(self, context):
        """Run the job's next step: None while it has more, else the operator's status."""
        try:
            done, total, what = next(self._job)
        except StopIteration as stop:
            return self.finish(context, stop.value)
        except self.failures as error:
            self.report({"ERROR"}, iface_(self.failure_message).format(error))
            return {"CANCELLED"}
        if self._shown:
            context.window_manager.progress_update(done / max(total, 1))
            context.workspace.status_text_set(iface_("{}: {} ({} of {}), Esc to cancel").format(
                iface_(self.bl_label), what, done + 1, total))
        return None

    def _end(self, context):
        wm = context.window_manager
        wm.event_timer_remove(self._timer)
        wm.progress_end()
        context.workspace.status_text_set(None)
