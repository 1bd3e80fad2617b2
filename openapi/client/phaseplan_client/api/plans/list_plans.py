from http import HTTPStatus
from typing import Any

import httpx

from ... import errors
from ...client import AuthenticatedClient, Client
from ...models.plan_list import PlanList
from ...models.problem_details import ProblemDetails
from ...types import UNSET, Response, Unset


def _get_kwargs(
    *,
    robot: None | str | Unset = UNSET,
    created_after: float | None | Unset = UNSET,
    created_before: float | None | Unset = UNSET,
    limit: int | Unset = 50,
    cursor: None | str | Unset = UNSET,
) -> dict[str, Any]:

    params: dict[str, Any] = {}

    json_robot: None | str | Unset
    if isinstance(robot, Unset):
        json_robot = UNSET
    else:
        json_robot = robot
    params["robot"] = json_robot

    json_created_after: float | None | Unset
    if isinstance(created_after, Unset):
        json_created_after = UNSET
    else:
        json_created_after = created_after
    params["created_after"] = json_created_after

    json_created_before: float | None | Unset
    if isinstance(created_before, Unset):
        json_created_before = UNSET
    else:
        json_created_before = created_before
    params["created_before"] = json_created_before

    params["limit"] = limit

    json_cursor: None | str | Unset
    if isinstance(cursor, Unset):
        json_cursor = UNSET
    else:
        json_cursor = cursor
    params["cursor"] = json_cursor

    params = {k: v for k, v in params.items() if v is not UNSET and v is not None}

    _kwargs: dict[str, Any] = {
        "method": "get",
        "url": "/plans",
        "params": params,
    }

    return _kwargs


def _parse_response(
    *, client: AuthenticatedClient | Client, response: httpx.Response
) -> PlanList | ProblemDetails | None:
    if response.status_code == 200:
        response_200 = PlanList.from_dict(response.json())

        return response_200

    if response.status_code == 405:
        response_405 = ProblemDetails.from_dict(response.json())

        return response_405

    if response.status_code == 422:
        response_422 = ProblemDetails.from_dict(response.json())

        return response_422

    if client.raise_on_unexpected_status:
        raise errors.UnexpectedStatus(response.status_code, response.content)
    else:
        return None


def _build_response(
    *, client: AuthenticatedClient | Client, response: httpx.Response
) -> Response[PlanList | ProblemDetails]:
    return Response(
        status_code=HTTPStatus(response.status_code),
        content=response.content,
        headers=response.headers,
        parsed=_parse_response(client=client, response=response),
    )


def sync_detailed(
    *,
    client: AuthenticatedClient | Client,
    robot: None | str | Unset = UNSET,
    created_after: float | None | Unset = UNSET,
    created_before: float | None | Unset = UNSET,
    limit: int | Unset = 50,
    cursor: None | str | Unset = UNSET,
) -> Response[PlanList | ProblemDetails]:
    """List Plans

     Stored plans, newest first, a page at a time.

    Args:
        robot (None | str | Unset): only this robot's plans
        created_after (float | None | Unset): s since the epoch, exclusive
        created_before (float | None | Unset): s since the epoch, exclusive
        limit (int | Unset): plans per page Default: 50.
        cursor (None | str | Unset): from the previous page's `next`

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Response[PlanList | ProblemDetails]
    """

    kwargs = _get_kwargs(
        robot=robot,
        created_after=created_after,
        created_before=created_before,
        limit=limit,
        cursor=cursor,
    )

    response = client.get_httpx_client().request(
        **kwargs,
    )

    return _build_response(client=client, response=response)


def sync(
    *,
    client: AuthenticatedClient | Client,
    robot: None | str | Unset = UNSET,
    created_after: float | None | Unset = UNSET,
    created_before: float | None | Unset = UNSET,
    limit: int | Unset = 50,
    cursor: None | str | Unset = UNSET,
) -> PlanList | ProblemDetails | None:
    """List Plans

     Stored plans, newest first, a page at a time.

    Args:
        robot (None | str | Unset): only this robot's plans
        created_after (float | None | Unset): s since the epoch, exclusive
        created_before (float | None | Unset): s since the epoch, exclusive
        limit (int | Unset): plans per page Default: 50.
        cursor (None | str | Unset): from the previous page's `next`

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        PlanList | ProblemDetails
    """

    return sync_detailed(
        client=client,
        robot=robot,
        created_after=created_after,
        created_before=created_before,
        limit=limit,
        cursor=cursor,
    ).parsed


async def asyncio_detailed(
    *,
    client: AuthenticatedClient | Client,
    robot: None | str | Unset = UNSET,
    created_after: float | None | Unset = UNSET,
    created_before: float | None | Unset = UNSET,
    limit: int | Unset = 50,
    cursor: None | str | Unset = UNSET,
) -> Response[PlanList | ProblemDetails]:
    """List Plans

     Stored plans, newest first, a page at a time.

    Args:
        robot (None | str | Unset): only this robot's plans
        created_after (float | None | Unset): s since the epoch, exclusive
        created_before (float | None | Unset): s since the epoch, exclusive
        limit (int | Unset): plans per page Default: 50.
        cursor (None | str | Unset): from the previous page's `next`

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Response[PlanList | ProblemDetails]
    """

    kwargs = _get_kwargs(
        robot=robot,
        created_after=created_after,
        created_before=created_before,
        limit=limit,
        cursor=cursor,
    )

    response = await client.get_async_httpx_client().request(**kwargs)

    return _build_response(client=client, response=response)


async def asyncio(
    *,
    client: AuthenticatedClient | Client,
    robot: None | str | Unset = UNSET,
    created_after: float | None | Unset = UNSET,
    created_before: float | None | Unset = UNSET,
    limit: int | Unset = 50,
    cursor: None | str | Unset = UNSET,
) -> PlanList | ProblemDetails | None:
    """List Plans

     Stored plans, newest first, a page at a time.

    Args:
        robot (None | str | Unset): only this robot's plans
        created_after (float | None | Unset): s since the epoch, exclusive
        created_before (float | None | Unset): s since the epoch, exclusive
        limit (int | Unset): plans per page Default: 50.
        cursor (None | str | Unset): from the previous page's `next`

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        PlanList | ProblemDetails
    """

    return (
        await asyncio_detailed(
            client=client,
            robot=robot,
            created_after=created_after,
            created_before=created_before,
            limit=limit,
            cursor=cursor,
        )
    ).parsed
