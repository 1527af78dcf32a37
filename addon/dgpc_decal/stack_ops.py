"""Operators on the decal stack of the active object: remove, move, re-apply, extract."""

import bpy
from bpy.props import EnumProperty, IntProperty


def _target(context):
    obj = context.active_object
    name = obj.get("dgpc_decal_of") if obj is not None else None
    if isinstance(name, str) and name in bpy.data.objects:  # a mesh-decal object: its target
        obj = bpy.data.objects[name]
    if obj is None or obj.type != "MESH":
        raise ValueError("no active mesh object")
    return obj


class _StackOperator:
    bl_options = {"REGISTER", "UNDO"}

    @classmethod
    def poll(cls, context):
        obj = context.active_object
        return obj is not None and obj.type == "MESH"

    def execute(self, context):
        try:
            return self.run(context, _target(context))
        except (ValueError, ImportError) as error:
            self.report({"ERROR"}, str(error))
            return {"CANCELLED"}
        except Exception as error:  # noqa: BLE001 - a report, not a traceback
            self.report({"ERROR"}, f"dgpc: unexpected error: {type(error).__name__}: {error}")
            return {"CANCELLED"}


class DGPC_OT_remove_decal(_StackOperator, bpy.types.Operator):
    """Remove the decal: its UVs, colours, nodes, or its mesh-decal object"""

    bl_idname = "dgpc.remove_decal"
    bl_label = "Remove Decal"
    index: IntProperty(name="Index", default=-1, description="Decal in the stack (-1: the active one)")

    def run(self, context, obj):
        from . import stack

        index = stack.decal_index(obj, self.index)
        name = stack.remove(obj, index)
        self.report({"INFO"}, f"removed decal '{name}'")
        return {"FINISHED"}


class DGPC_OT_move_decal(_StackOperator, bpy.types.Operator):
    """Move the decal up (on top of more decals) or down the stack"""

    bl_idname = "dgpc.move_decal"
    bl_label = "Move Decal"
    index: IntProperty(name="Index", default=-1, description="Decal in the stack (-1: the active one)")
    direction: EnumProperty(name="Direction", items=[("UP", "Up", "Towards the top of the stack"),
                                                     ("DOWN", "Down", "Towards the bottom")], default="UP")

    def run(self, context, obj):
        from . import stack

        index = stack.decal_index(obj, self.index)
        if stack.move(obj, index, self.direction) == index:  # already at the top or bottom: no undo step
            self.report({"INFO"}, f"'{obj.dgpc.decals[index].name}' is already at the "
                        f"{'top' if self.direction == 'UP' else 'bottom'} of the stack")
            return {"CANCELLED"}
        return {"FINISHED"}


class DGPC_OT_reapply_decals(_StackOperator, bpy.types.Operator):
    """Compute every decal of the object again at its anchor, after the mesh was edited"""

    bl_idname = "dgpc.reapply_decals"
    bl_label = "Re-apply Decals"

    def run(self, context, obj):
        from . import decal_logic, stack

        if not obj.dgpc.decals:
            self.report({"INFO"}, f"'{obj.name}' has no decals")
            return {"CANCELLED"}
        reports = stack.reapply(obj)
        names = [d.name for d in obj.dgpc.decals]  # reapply keeps the list order
        said = set()
        for name, report in zip(names, reports):  # each warning names its decal: there are many
            for warning in report.warnings:
                if warning.startswith("mesh "):  # about the mesh (its defects): once
                    if warning not in said:
                        said.add(warning)
                        self.report({"WARNING"}, warning)
                else:
                    self.report({"WARNING"}, f"{name}: {warning}")
        worst = max(range(len(reports)), key=lambda k: reports[k].max_abs_sigma)
        words = decal_logic.stretch_words(reports[worst].max_abs_sigma)
        if words != "no visible stretch":
            words += f" (in '{names[worst]}')"
        self.report({"INFO"}, f"re-applied {len(reports)} decal{'s' if len(reports) != 1 else ''}; {words}")
        return {"FINISHED"}


class DGPC_OT_extract_decal(_StackOperator, bpy.types.Operator):
    """Make the decal a mesh-decal object: the faces it covers, lifted, with its own UVs and material"""

    bl_idname = "dgpc.extract_decal"
    bl_label = "Extract as Object"
    index: IntProperty(name="Index", default=-1, description="Decal in the stack (-1: the active one)")

    def run(self, context, obj):
        from . import stack

        index = stack.decal_index(obj, self.index)
        report = stack.extract(obj, index)
        self.report({"INFO"}, report.message(obj.dgpc.decals[index]))
        return {"FINISHED"}


class DGPC_OT_make_single_user(_StackOperator, bpy.types.Operator):
    """Give the active object its own copy of its shared mesh, so that decals change it alone"""

    bl_idname = "dgpc.make_single_user"
    bl_label = "Make Single User"

    def run(self, context, obj):
        if obj.data.users <= 1:
            self.report({"INFO"}, f"'{obj.name}' already has its own mesh")
            return {"CANCELLED"}
        obj.data = obj.data.copy()
        self.report({"INFO"}, f"'{obj.name}' now has its own mesh '{obj.data.name}'")
        return {"FINISHED"}


CLASSES = (DGPC_OT_remove_decal, DGPC_OT_move_decal, DGPC_OT_reapply_decals, DGPC_OT_extract_decal,
           DGPC_OT_make_single_user)
