"""``ambush_planner_node``: plans randomized routes on the maps it receives (work in progress)."""
from __future__ import annotations

import rclpy
from ambush_planner_msgs.srv import DispatchRoute, PlanRoute
from rclpy.node import Node


class AmbushPlannerNode(Node):
    """Serves ``~/plan_route`` and ``~/dispatch``."""

    def __init__(self) -> None:
        super().__init__('ambush_planner')
        self._map = None
        self._plans: dict[str, object] = {}
        self.create_service(PlanRoute, '~/plan_route', self._on_plan_route)
        self.create_service(DispatchRoute, '~/dispatch', self._on_dispatch)
        self.get_logger().info('ambush_planner ready: waiting for a map')

    def _on_plan_route(self, request: PlanRoute.Request, response: PlanRoute.Response):
        if self._map is None:
            response.error_code = PlanRoute.Response.NO_MAP
            response.error_msg = 'no map received yet: publish a nav_msgs/OccupancyGrid on "map" ' \
                                 'or an ambush_planner_msgs/PolygonMap on "polygon_map"'
        return response

    def _on_dispatch(self, request: DispatchRoute.Request, response: DispatchRoute.Response):
        if not self._plans:
            response.error_code = DispatchRoute.Response.NO_PLAN
            response.error_msg = 'no plan yet: call ~/plan_route first'
        return response


def main(args: list[str] | None = None) -> None:
    rclpy.init(args=args)
    node = AmbushPlannerNode()
    try:
        rclpy.spin(node)
    except (KeyboardInterrupt, rclpy.executors.ExternalShutdownException):
        pass
    finally:
        node.destroy_node()
        rclpy.try_shutdown()


if __name__ == '__main__':
    main()
