"""Write a running node's parameters as `ros2 param dump NODE` does (ros2cli is not on
PyPI): every parameter, nested by its dots, under `/NODE: ros__parameters:`; or compare
two such files value by value.

  param_dump.py dump NODE OUT
  param_dump.py same A B"""
import sys

import rclpy
import yaml
from rcl_interfaces.srv import GetParameters, ListParameters

from common import spin_until

FIELDS = {1: 'bool_value', 2: 'integer_value', 3: 'double_value', 4: 'string_value',
          9: 'string_array_value', 8: 'double_array_value', 7: 'integer_array_value'}


def call(node, client, req):
    spin_until(node, client.service_is_ready, 20.0, client.srv_name)
    fut = client.call_async(req)
    spin_until(node, fut.done, 20.0, client.srv_name)
    return fut.result()


def dump(name: str, out: str) -> None:
    rclpy.init()
    node = rclpy.create_node('param_dumper')
    names = call(node, node.create_client(ListParameters, f'/{name}/list_parameters'),
                 ListParameters.Request()).result.names
    values = call(node, node.create_client(GetParameters, f'/{name}/get_parameters'),
                  GetParameters.Request(names=names)).values
    tree: dict = {}
    for n, v in zip(names, values):
        value = getattr(v, FIELDS[v.type])
        parts = n.split('.')
        d = tree
        for p in parts[:-1]:
            d = d.setdefault(p, {})
        d[parts[-1]] = list(value) if isinstance(value, (list, tuple)) or hasattr(
            value, 'tolist') else value
    with open(out, 'w', encoding='utf-8') as f:
        yaml.safe_dump({f'/{name}': {'ros__parameters': tree}}, f)
    node.destroy_node()
    rclpy.shutdown()
    print(f'dumped {len(names)} parameters of /{name}')


def same(a: str, b: str) -> int:
    da, db = (yaml.safe_load(open(p, encoding='utf-8')) for p in (a, b))
    if da != db:
        print(f'{a} and {b} differ')
        return 1
    print('the dump of the restarted node equals the first')
    return 0


if __name__ == '__main__':
    if sys.argv[1] == 'dump':
        dump(sys.argv[2], sys.argv[3])
    else:
        sys.exit(same(sys.argv[2], sys.argv[3]))
